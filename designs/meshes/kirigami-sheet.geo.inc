// Kirigami sheet: the rectangle 20 x 10 (x along the director) cut by seven columns of slots
// across it, 0.3 wide along x, at x = 2.5, 5, ..., 17.5. The odd columns (1st, 3rd, ...)
// have one inner slot, y in [2, 8]; the even ones two notches from the long edges, y in
// [0, 3] and [7, 10]. Every straight path from x = 0 to x = 20 crosses slots or runs round
// them through the ligaments, so that holding both ends and heating (the sheet contracting
// along the director) opens the slots. The includer sets lc, the element size.
SetFactory("OpenCASCADE");
L = 20;
W = 10;
gap = 0.3;
Rectangle(1) = {0, 0, 0, L, W};
k = 100;
For i In {1:7}
  xc = 2.5 * i;
  If (i % 2 == 1)
    // two halves, so that the faces have a node at mid-height y = 5
    Rectangle(k) = {xc - gap / 2, 2, 0, gap, 3};
    Rectangle(k + 1) = {xc - gap / 2, 5, 0, gap, 3};
    k += 2;
  Else
    Rectangle(k) = {xc - gap / 2, -1, 0, gap, 4};
    Rectangle(k + 1) = {xc - gap / 2, 7, 0, gap, 4};
    k += 2;
  EndIf
EndFor
BooleanDifference(200) = { Surface{1}; Delete; }{ Surface{100:k - 1}; Delete; };
MeshSize{ PointsOf{ Surface{200}; } } = lc;
Mesh.MeshSizeMax = lc;

eps = 1e-6;
Physical Curve("x_min") = Curve In BoundingBox{-eps, -eps, -eps, eps, W + eps, eps};
Physical Curve("x_max") = Curve In BoundingBox{L - eps, -eps, -eps, L + eps, W + eps, eps};
// the faces of the slots: every curve strictly inside 0 < x < L, off the long edges
cuts[] = Curve In BoundingBox{eps, -eps, -eps, L - eps, W + eps, eps};
bottom[] = Curve In BoundingBox{-eps, -eps, -eps, L + eps, eps, eps};
top[] = Curve In BoundingBox{-eps, W - eps, -eps, L + eps, W + eps, eps};
cuts[] -= {bottom[], top[]};
Physical Curve("cuts") = {cuts[]};
Physical Surface("sheet") = {200};
