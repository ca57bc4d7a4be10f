# The whole product of online.yaml's axes (issue 17, part 6): hidden share x late
# obstacles x sensor range x noise (margin = noise) x strategy x planner on the closed
# hexagon among 64 random point obstacles, ten feasible scene seeds: 4,320 trials. Each
# sweep below is the same product (the same trials, run once) seen against another axis:
# its figure and table pool the other axes.
# Run: beadpath study run python/beadpath/study/online-full.yaml --out DIR
name: online-full
description: >-
  The online study's whole grid: every hidden share, late-obstacle count, sensor range
  and noise with every planner and re-planning strategy, on the closed hexagon.
oracle: auto
sweeps:
  - &grid
    name: hidden
    title: Hidden obstacles (pooled over late, range, noise)
    x: hidden
    cases: [{structure: closed, arrangement: random, count: 64}]
    # the first ten feasible scene seeds (shared/data/feasible-seeds.json, clearance 20 mm)
    scene_seeds: [5, 6, 9, 11, 13, 14, 15, 16, 17, 20]
    planners: [tangent, astar, theta_star]
    online:
      hidden: [0, 0.25, 0.5, 1]
      late: [0, 2, 8]
      range: [75, 150, 300]
      noise: [0, 5]
      strategy: [unclear, always]
  - <<: *grid
    name: late
    title: Obstacles put down while printing (pooled over hidden, range, noise)
    x: late
  - <<: *grid
    name: range
    title: Sensor range (pooled over hidden, late, noise)
    x: range
  - <<: *grid
    name: noise
    title: Sensor noise, margin = noise (pooled over hidden, late, range)
    x: noise
