# A KUKA robot with a concrete pump on $OUT[5] (KRL): TOOL_DATA[2] is the nozzle and
# BASE_DATA[3] the site frame (to measure on the cell); the pump is switched by TRIGGER
# with its dead time as a negative DELAY (lead 30 mm, lag 20 mm), the nozzle follows the
# path's tangent (the frames' A angle), 10 mm layers at 60 mm/s, a layer under 60 s waits.
name: kuka-robot
layer_height: 10
wall_height: 100
print_speed: 60
travel_speed: 150
travel_lift: 20
bead: {shape: stadium}
feedstock: {kind: volumetric}
open_wall: alternate
arc_tolerance: 0.05
motion: {acceleration: 1000, junction_deviation: 1.0}
process:
  pump: {lead: 30, lag: 20}
  purge: {prime: 5}
  layer_time: {min: 60, max: 900, action: wait}
  orientation: {mode: tangent}
krl:
  name: bp_print
  start: BP_HOME
  base: 3
  tool: 2
  output: 5
  orientation: [0, 90, 0]
  cdis_fraction: 0.1
  arcs: circ
