MODULE BeadpathPrint_1
  ! beadpath print, part 1 of 1: layers 1 to 2
  PROC print_layer_1()
    ! layer 1 of 2 (index 0), z=10.000
    MoveL [[20.000,60.000,40.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], vTravel, zBead, tExtruder \WObj:=wobjSite;
    MoveL [[20.000,60.000,10.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], vTravel, fine, tExtruder \WObj:=wobjSite;
    SetDO doExtrude, 1;
    MoveL [[97.480,69.841,10.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], vPrint, zBead, tExtruder \WObj:=wobjSite;
    MoveC [[100.000,70.000,10.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], [[102.520,69.841,10.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], vPrint, zBead, tExtruder \WObj:=wobjSite;
    MoveL [[180.000,60.000,10.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], vPrint, fine, tExtruder \WObj:=wobjSite;
  ENDPROC
  PROC print_layer_2()
    ! layer 2 of 2 (index 1), z=20.000
    SetDO doExtrude, 0;
    MoveL [[180.000,60.000,20.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], vTravel, fine, tExtruder \WObj:=wobjSite;
    SetDO doExtrude, 1;
    MoveL [[102.520,69.841,20.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], vPrint, zBead, tExtruder \WObj:=wobjSite;
    MoveC [[100.000,70.000,20.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], [[97.480,69.841,20.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], vPrint, zBead, tExtruder \WObj:=wobjSite;
    MoveL [[20.000,60.000,20.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], vPrint, fine, tExtruder \WObj:=wobjSite;
    SetDO doExtrude, 0;
    MoveL [[20.000,60.000,40.000],[0,1,0,0],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]], vTravel, fine, tExtruder \WObj:=wobjSite;
  ENDPROC
ENDMODULE
