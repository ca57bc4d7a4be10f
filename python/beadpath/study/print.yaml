# The print options of issue 16 swept on random floor plans (beadpath.generate.floor_plan):
# joining, the print order, seams, lifts and the layer mode, with the exact planner.
# Each row of the report's print table: pump starts before -> after joining, the tour's
# travel estimate, the planned travel length, lifts and layer shifts over the limit.
# Run: beadpath study run python/beadpath/study/print.yaml --out DIR
name: print-options
description: >-
  How joining, the print order, seams, lifts and the layer mode change a print's pump
  starts, travel length and lifts on random floor plans (T, L and X junctions, closed
  rooms, partial-height obstacles).
seeds: 10
oracle: none        # the planner under test is the exact one: its status is the verdict
sweeps:
  - name: join-order
    title: Joining and the print order
    x: join
    floor_plans: {walls: [6, 12], obstacles: [40], layers: 10}
    planners: [tangent]
    print: {join: [false, true], order: [auto, given]}
  - name: lift
    title: Lifting over the wet beads
    x: lift
    floor_plans: {walls: [12], obstacles: [40], layers: 10}
    planners: [tangent]
    print: {lift: [never, when_needed, always]}
  - name: layers
    title: One path for all layers or per group of layers
    x: layer_mode
    floor_plans: {walls: [12], obstacles: [40, 120], partial: 0.8, layers: 10}
    planners: [tangent]
    print: {layer_mode: [all, each], seam: [aligned, staggered]}
