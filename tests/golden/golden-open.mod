MODULE BP_Print
  ! beadpath RAPID, profile gantry-pump; scene golden-open, planner hand
  ! 2 layers x 10 mm, bead 10 mm, toolpath 161.258 mm; coordinates in wobjSite (the workspace frame)
  ! tooldata and wobjdata are placeholders: set them to the real tool and site frame
  PERS tooldata tExtruder := [TRUE,[[0,0,200],[1,0,0,0]],[5,[0,0,100],[1,0,0,0],0,0,0]];
  PERS wobjdata wobjSite := [FALSE,TRUE,"",[[0,0,0],[1,0,0,0]],[[0,0,0],[1,0,0,0]]];
  CONST speeddata vPrint := [80,500,5000,1000];
  CONST speeddata vTravel := [150,500,5000,1000];
  CONST zonedata zBead := [FALSE,1,1.5,1.5,0.15,1.5,0.15];

  PROC main()
    ConfL \Off;
    SetDO doExtrude, 0;
    BP_Print_1;
    SetDO doExtrude, 0;
  ENDPROC
ENDMODULE
