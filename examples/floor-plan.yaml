# A floor plan to print (issue 16): 9 structures, 30 legs. The building's shell (closed, id
# shell), 7 open walls (w0 ...) meeting it and each other in 6 T, 13 L (corners included) and
# 2 X junctions (every junction is a vertex of each structure that meets there) and a free-
# standing closed room. 8 layers of 20 mm (160 mm); the low walls w3 have fewer layers, room0
# starts on layer 1. 36 obstacles (circles and boxes), 20 of them with a height range in
# obstacles.sources (item and note name them: low 6, high 4, band 6, above the print 4): each
# meets only the layers whose band [k h, (k + 1) h] its range overlaps. A few small circles
# stand across a wall's leg: that wall goes round them.
#
#   beadpath plan examples/floor-plan.yaml --planner tangent --out out/
#
# Written by examples/floor-plan.py (beadpath.generate.floor_plan, seed 7); mm.
name: floor-plan
workspace:
  width: 8818.6
  height: 6343.2
bead_width: 40.0
structures:
- id: shell
  kind: closed
  vertices:
  - [600.0, 600.0]
  - [2500.1, 600.0]
  - [4617.8, 600.0]
  - [6638.4, 600.0]
  - [8218.6, 600.0]
  - [8218.6, 2240.1]
  - [8218.6, 4339.0]
  - [8218.6, 5743.2]
  - [6638.4, 5743.2]
  - [4617.8, 5743.2]
  - [2500.1, 5743.2]
  - [600.0, 5743.2]
  - [600.0, 4339.0]
  - [600.0, 2240.1]
- id: w0
  kind: open
  vertices:
  - [2500.1, 600.0]
  - [2500.1, 2240.1]
- id: w1
  kind: open
  vertices:
  - [2500.1, 4339.0]
  - [2500.1, 5743.2]
- id: w2
  kind: open
  vertices:
  - [4617.8, 600.0]
  - [4617.8, 2240.1]
  - [4617.8, 4339.0]
  - [4617.8, 5743.2]
- id: w3
  kind: open
  vertices:
  - [6638.4, 600.0]
  - [6638.4, 2240.1]
  layers: 4
- id: w4
  kind: open
  vertices:
  - [6638.4, 4339.0]
  - [6638.4, 5743.2]
- id: w5
  kind: open
  vertices:
  - [2500.1, 2240.1]
  - [4617.8, 2240.1]
  - [6638.4, 2240.1]
- id: w6
  kind: open
  vertices:
  - [2500.1, 4339.0]
  - [4617.8, 4339.0]
  - [6638.4, 4339.0]
- id: room0
  kind: closed
  vertices:
  - [6958.4, 920.0]
  - [7898.6, 920.0]
  - [7898.6, 1694.4]
  - [7672.8, 1920.1]
  - [6958.4, 1920.1]
  start_layer: 1
  layers: 7
print:
  layers: 8
  layer_height: 20.0
obstacles:
  circles:
  - [7219.5, 593.7, 55.9]
  - [3336.7, 4351.4, 39.4]
  - [6634.5, 5242.8, 42.8]
  - [6628.5, 1488.0, 56.3]
  - [1329.7, 2793.0, 132.4]
  - [852.8, 6139.1, 180.9]
  - [7971.2, 3613.8, 94.6]
  - [5657.7, 3613.7, 134.0]
  - [6625.6, 159.8, 65.5]
  - [3202.3, 1138.0, 230.7]
  - [5538.9, 4029.4, 71.1]
  - [178.3, 1603.4, 93.8]
  - [1686.6, 3643.5, 204.3]
  - [8466.4, 5417.1, 121.0]
  - [5632.9, 3865.1, 179.0]
  - [5841.8, 5268.4, 126.9]
  - [7344.0, 3932.3, 138.3]
  - [7282.1, 4276.6, 71.6]
  - [3483.5, 4067.4, 196.7]
  - [3935.5, 4759.9, 224.6]
  - [1915.3, 4878.6, 145.2]
  - [287.1, 1990.6, 189.6]
  polygons:
  - - [2170.0, 35.1]
    - [2322.8, 279.6]
    - [2053.9, 447.7]
    - [1901.1, 203.2]
  - - [1270.0, 6223.6]
    - [1017.5, 6330.3]
    - [897.4, 6046.0]
    - [1150.0, 5939.4]
  - - [3230.4, 3774.5]
    - [3046.9, 3941.3]
    - [2840.5, 3714.1]
    - [3024.0, 3547.4]
  - - [1360.7, 2757.1]
    - [1261.1, 2832.9]
    - [1051.5, 2557.3]
    - [1151.1, 2481.5]
  - - [5038.0, 2456.7]
    - [5299.9, 2514.2]
    - [5203.1, 2955.9]
    - [4941.1, 2898.4]
  - - [4021.7, 3313.9]
    - [3911.0, 3492.8]
    - [3562.2, 3276.8]
    - [3673.0, 3098.0]
  - - [6305.7, 3816.6]
    - [6498.4, 3959.3]
    - [6341.6, 4171.0]
    - [6149.0, 4028.3]
  - - [4445.2, 3632.7]
    - [4469.9, 3861.8]
    - [4006.5, 3911.7]
    - [3981.8, 3682.6]
  - - [3834.9, 4872.3]
    - [3466.2, 4975.3]
    - [3423.0, 4820.4]
    - [3791.7, 4717.5]
  - - [4923.0, 59.7]
    - [5102.3, 71.6]
    - [5078.3, 434.9]
    - [4898.9, 423.0]
  - - [5758.6, 5351.6]
    - [5541.2, 5447.9]
    - [5387.3, 5100.5]
    - [5604.7, 5004.2]
  - - [1980.2, 3434.3]
    - [2015.1, 3688.4]
    - [1806.1, 3717.2]
    - [1771.1, 3463.0]
  - - [7977.3, 2476.8]
    - [7859.1, 2576.8]
    - [7612.5, 2285.3]
    - [7730.7, 2185.3]
  - - [3853.7, 75.1]
    - [3806.4, 386.8]
    - [3549.8, 347.8]
    - [3597.2, 36.1]
  sources:
  - kind: circles
    first: 0
    count: 1
    item: circles[0]
    note: band
    z: [123.5, 139.5]
  - kind: circles
    first: 2
    count: 1
    item: circles[2]
    note: low
    z: [0.0, 49.4]
  - kind: circles
    first: 3
    count: 1
    item: circles[3]
    note: high
    z: [37.8, 320.0]
  - kind: circles
    first: 4
    count: 1
    item: circles[4]
    note: low
    z: [0.0, 78.2]
  - kind: circles
    first: 5
    count: 1
    item: circles[5]
    note: low
    z: [0.0, 53.8]
  - kind: circles
    first: 6
    count: 1
    item: circles[6]
    note: band
    z: [81.8, 97.8]
  - kind: polygons
    first: 0
    count: 1
    item: polygons[0]
    note: above
    z: [200.0, 320.0]
  - kind: circles
    first: 8
    count: 1
    item: circles[8]
    note: above
    z: [200.0, 320.0]
  - kind: polygons
    first: 2
    count: 1
    item: polygons[2]
    note: band
    z: [47.3, 80.7]
  - kind: polygons
    first: 3
    count: 1
    item: polygons[3]
    note: above
    z: [200.0, 320.0]
  - kind: circles
    first: 9
    count: 1
    item: circles[9]
    note: high
    z: [31.4, 320.0]
  - kind: polygons
    first: 4
    count: 1
    item: polygons[4]
    note: band
    z: [109.2, 125.2]
  - kind: polygons
    first: 9
    count: 1
    item: polygons[9]
    note: high
    z: [42.6, 320.0]
  - kind: circles
    first: 14
    count: 1
    item: circles[14]
    note: low
    z: [0.0, 41.4]
  - kind: polygons
    first: 11
    count: 1
    item: polygons[11]
    note: low
    z: [0.0, 88.4]
  - kind: circles
    first: 15
    count: 1
    item: circles[15]
    note: above
    z: [200.0, 320.0]
  - kind: circles
    first: 17
    count: 1
    item: circles[17]
    note: low
    z: [0.0, 101.5]
  - kind: circles
    first: 18
    count: 1
    item: circles[18]
    note: high
    z: [47.4, 320.0]
  - kind: circles
    first: 20
    count: 1
    item: circles[20]
    note: band
    z: [25.7, 131.3]
  - kind: circles
    first: 21
    count: 1
    item: circles[21]
    note: band
    z: [69.8, 104.7]
meta:
  generator:
    function: beadpath.generate.floor_plan
    seed: 7
    walls: 7
    obstacles: 36
    partial: 0.5
    rooms: 1
    layers: 8
    bead_width: 40.0
    cell: [1400.0, 2200.0]
    on_walls: 0.12
    l_walls: 0.3
    crossings: 1
    varied: true
