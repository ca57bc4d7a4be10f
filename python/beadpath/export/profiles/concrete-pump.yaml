# A concrete gantry printer fed by a pump at constant flow (the default for beads of 5 mm
# and more): E counts mm^3 of mortar, stadium bead, 10 mm layers, arcs as G2/G3, walls
# printed back and forth, 60 mm/s (3,600 mm/min, the synchronised speed ETH reported in
# 2025). The motion limits time the program: a heavy gantry accelerates at 300 mm/s^2 and
# rounds corners within 2 mm at speed; where it slows down the bead widens (the flow is
# constant), which `beadpath export` reports. The pump (a relay on M42 P0; its motor on E)
# is switched 30 mm of travel ahead of each bead and 20 mm before its end (the hose's dead
# time), primed 5 s before the first bead, and a layer printed in under 60 s waits for the
# mortar to carry the next one (over 15 min the layer below may have set: reported).
name: concrete-pump
layer_height: 10
wall_height: 100
print_speed: 60
travel_speed: 150
travel_lift: 20
bead: {shape: stadium}
feedstock: {kind: volumetric}
open_wall: alternate
arc_tolerance: 0.05
motion: {acceleration: 300, junction_deviation: 2.0}
process:
  pump: {on_command: "M42 P0 S1", off_command: "M42 P0 S0", lead: 30, lag: 20}
  purge: {prime: 5}
  layer_time: {min: 60, max: 900, action: wait}
  nozzle: {diameter: 25, max_ratio: 2.0}
gcode:
  e_mode: relative
  arcs: g2g3
  start: |
    ; concrete pump start: {name}, {layers} layers of {layer_height:g} mm, bead {bead_width:g} mm
    G28 ; home all axes
    G0 Z{safe_z:.3f} F{travel_feed:.0f}
  end: |
    M42 P0 S0 ; pump off
    G0 Z{safe_z:.3f} F{travel_feed:.0f}
    ; park by hand: homing after the print is motion verify cannot check
