// The kirigami sheet of kirigami-sheet.geo.inc meshed with triangles of size 0.4.
lc = 0.4;
Include "kirigami-sheet.geo.inc";
