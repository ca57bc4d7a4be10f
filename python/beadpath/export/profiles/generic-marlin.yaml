# Generic Marlin / RepRap printer: filament extruder, relative E, arcs as G1 polylines.
# Start from it in your own settings with `base: generic-marlin` and override any key.
name: generic-marlin
layer_height: null        # default: half the scene's bead width
layers: 5
print_speed: 40           # mm/s
travel_speed: 120         # mm/s
travel_lift: 5            # mm above the layer for travel moves
bead: {shape: rectangle}  # width: the scene's bead_width
feedstock: {kind: filament, diameter: 1.75}
open_wall: travel
arc_tolerance: 0.02
process:
  nozzle: {diameter: 0.4}   # export warns when the bead does not fit it (0.4 to 1 mm)
  retract: {length: 0}      # e.g. {length: 0.8, speed: 35, min_travel: 2} to retract the filament
gcode:
  e_mode: relative
  arcs: polyline
  start: |
    ; generic Marlin/RepRap start
    M140 S0 ; bed off (set your own)
    G28 ; home
    G0 Z{safe_z:.3f} F{travel_feed:.0f}
  end: |
    ; generic end
    G0 Z{safe_z:.3f} F{travel_feed:.0f}
    M84 ; motors off
