# A hand-made site: a wall from (60, 60) to (940, 540) past two columns (circles of
# radius > 0), a pipe run and a rectangular pit (polygons), and a few rebar stubs
# (point obstacles). Plan it with:  beadpath plan examples/site-columns-and-walls.yaml --out out/
name: site-columns-and-walls
workspace: {width: 1000, height: 600}
bead_width: 30
clearance: 25
structure:
  kind: open
  vertices: [[60, 60], [500, 300], [940, 540]]
obstacles:
  circles:
    - [250, 150, 40]     # column
    - [700, 420, 55]     # column
    - [400, 420, 0]      # rebar stub
    - [620, 180, 0]
    - [820, 300, 0]
  polygons:
    - [[300, 250], [420, 250], [420, 290], [300, 290]]            # pipe run
    - [[560, 250], [660, 250], [660, 330], [600, 360], [560, 330]]  # pit
planner: {name: astar, params: {grid_size: 10}, seed: 0}
