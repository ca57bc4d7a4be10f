# Online printing (issue 17, part 6): the paper's closed hexagon among 64 random point
# obstacles, printed online under scenarios drawn from each scene
# (beadpath.online.scenarios.online_events): a share of the obstacles hidden until the
# head's sensor sees them, obstacles put down on the path while it prints, the sensor's
# range and noise; three planners, two re-planning strategies. One axis at a time around
# the centre (hidden 0.5, no late obstacle, range 150 mm, no noise); the whole product is
# online-full.yaml.
# Run: beadpath study run python/beadpath/study/online.yaml --out DIR
name: online
description: >-
  How often an online print of the closed hexagon completes, how often and how fast it
  re-plans, and how much longer the printed path is than the offline plan with full
  knowledge (the competitive ratio), as obstacles are hidden, put down late, or seen
  from near or far and with noise.
oracle: auto        # judges the world with every obstacle (late ones too)
sweeps:
  - &hidden
    name: hidden
    title: Hidden obstacles
    x: hidden
    cases: [{structure: closed, arrangement: random, count: 64}]
    # the first ten feasible scene seeds (shared/data/feasible-seeds.json, clearance 20 mm)
    scene_seeds: [5, 6, 9, 11, 13, 14, 15, 16, 17, 20]
    planners: [tangent, astar, theta_star]
    online: {hidden: [0, 0.25, 0.5, 1], strategy: [unclear, always]}
  - <<: *hidden
    name: late
    title: Obstacles put down while printing
    x: late
    online: {hidden: [0.5], late: [0, 2, 8], strategy: [unclear, always]}
  - <<: *hidden
    name: range
    title: Sensor range
    x: range
    online: {hidden: [0.5], range: [75, 150, 300], strategy: [unclear, always]}
  - <<: *hidden
    name: noise
    title: Sensor noise (margin = noise)
    x: noise
    online: {hidden: [0.5], noise: [0, 5], strategy: [unclear, always]}
