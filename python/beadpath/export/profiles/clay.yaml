# A clay / paste extruder on a gantry (a ram or auger on E, E in mm^3): 6 mm nozzle, beads
# of 6 to 12 mm, 3 mm layers at 25 mm/s. Paste slumps when a layer lands too soon: a layer
# under 20 s waits; one over 10 min is reported (the clay below has dried). The auger keeps
# pushing a little after it stops (lag 5 mm) and needs a moment to build pressure (prime 2 s).
name: clay
layer_height: 3
layers: 20
print_speed: 25
travel_speed: 80
travel_lift: 5
bead: {shape: stadium}
feedstock: {kind: volumetric}
open_wall: alternate
arc_tolerance: 0.02
motion: {acceleration: 400, junction_deviation: 0.5}
process:
  pump: {on_command: "M42 P1 S1", off_command: "M42 P1 S0", lead: 3, lag: 5}
  purge: {prime: 2}
  layer_time: {min: 20, max: 600, action: wait}
  nozzle: {diameter: 6, max_ratio: 2.0}
gcode:
  e_mode: relative
  arcs: g2g3
  start: |
    ; clay extruder start: {name}, {layers} layers of {layer_height:g} mm, bead {bead_width:g} mm
    G28 ; home all axes
    G0 Z{safe_z:.3f} F{travel_feed:.0f}
  end: |
    M42 P1 S0 ; auger off
    G0 Z{safe_z:.3f} F{travel_feed:.0f}
