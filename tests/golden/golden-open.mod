MODULE BeadpathPrint
  ! beadpath RAPID, profile gantry-pump; scene golden-open, planner hand
  ! 2 layers x 10 mm, bead 10 mm, toolpath 161.258 mm; coordinates in wobjSite (the workspace frame)
  ! flow constant: the bead widens where the machine slows down (to 10.0 mm at the slowest point; the output is on or off)
  ! The program needs:
  !   tooldata tExtruder and wobjdata wobjSite: placeholders below, set them to the real tool and site frame
  !   digital output doExtrude: extrusion on (1) / off (0), defined in the I/O configuration
  !   jointtarget jStart: the safe start pose [0,0,0,0,90,0] deg, reached by MoveAbsJ first; check it for your cell
  !   the modules golden-open.mod, golden-open_1.mod loaded into the task
  PERS tooldata tExtruder := [TRUE,[[0,0,200],[1,0,0,0]],[5,[0,0,100],[1,0,0,0],0,0,0]];
  PERS wobjdata wobjSite := [FALSE,TRUE,"",[[0,0,0],[1,0,0,0]],[[0,0,0],[1,0,0,0]]];
  CONST jointtarget jStart := [[0,0,0,0,90,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
  CONST speeddata vPrint := [80,500,5000,1000];
  CONST speeddata vTravel := [150,500,5000,1000];
  CONST zonedata zBead := [FALSE,1,1.5,1.5,0.15,1.5,0.15];

  PROC main()
    ConfL \Off;
    SetDO doExtrude, 0;
    MoveAbsJ jStart, vTravel, fine, tExtruder \WObj:=wobjSite;
    print_layer_1;
    print_layer_2;
    SetDO doExtrude, 0;
  ENDPROC
ENDMODULE
