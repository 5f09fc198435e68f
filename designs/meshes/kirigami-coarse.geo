// The kirigami sheet of kirigami-sheet.geo.inc meshed with triangles of size 0.8 (the mesh
// of the tests, beside kirigami.geo's 0.4 for the convergence check).
lc = 0.8;
Include "kirigami-sheet.geo.inc";
