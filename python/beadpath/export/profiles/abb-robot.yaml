# An ABB robot with a concrete pump on a digital output (RAPID, TriggL): the tool (the
# nozzle's TCP 350 mm along the flange's z, 12 kg) and the work object (the site frame,
# 1200 mm in front of the robot) are placeholders to measure; the pump is switched by
# TriggEquip with its dead time (lead 30 mm, lag 20 mm), the nozzle follows the path's
# tangent (the robtargets' quaternions), 10 mm layers at 60 mm/s, a layer under 60 s waits.
name: abb-robot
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
rapid:
  module: BeadpathPrint
  tool: tNozzle
  tool_tcp: [0, 0, 350]
  tool_mass: 12
  wobj: wobjSite
  wobj_origin: [1200, 0, 0]
  extrusion: triggl
  signal: doPump
  start: jHome
  start_joints: [0, 0, 0, 0, 90, 0]
  zone_fraction: 0.1
  arcs: movec
