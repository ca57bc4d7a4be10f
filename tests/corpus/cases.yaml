# The malformed-input corpus (written by make_corpus.py; see tests/test_corpus.py).
- id: scenes/unclosed_flow.yaml
  class: syntax / encoding
  file: scenes/unclosed_flow.yaml
  cli: &id001
  - plan
  - '{file}'
  - --out
  - '{out}'
  - --no-plot
  exit: 2
  message: cannot parse
- id: scenes/tab_indent.yaml
  class: syntax / encoding
  file: scenes/tab_indent.yaml
  cli: *id001
  exit: 2
  message: cannot parse
- id: scenes/bad_json.json
  class: syntax / encoding
  file: scenes/bad_json.json
  cli: *id001
  exit: 2
  message: cannot parse
- id: scenes/empty.yaml
  class: syntax / encoding
  file: scenes/empty.yaml
  cli: *id001
  exit: 2
  message: scene
- id: scenes/top_list.yaml
  class: syntax / encoding
  file: scenes/top_list.yaml
  cli: *id001
  exit: 2
  message: scene
- id: scenes/top_scalar.yaml
  class: syntax / encoding
  file: scenes/top_scalar.yaml
  cli: *id001
  exit: 2
  message: scene
- id: scenes/top_list.json
  class: syntax / encoding
  file: scenes/top_list.json
  cli: *id001
  exit: 2
  message: scene
- id: scenes/latin1.yaml
  class: syntax / encoding
  file: scenes/latin1.yaml
  cli: *id001
  exit: 2
  message: UTF-8
- id: scenes/utf16.yaml
  class: syntax / encoding
  file: scenes/utf16.yaml
  cli: *id001
  exit: 2
  message: UTF-8
- id: scenes/latin1.json
  class: syntax / encoding
  file: scenes/latin1.json
  cli: *id001
  exit: 2
  message: UTF-8
- id: scenes/wrong_suffix.txt
  class: syntax / encoding
  file: scenes/wrong_suffix.txt
  cli: *id001
  exit: 2
  message: extension
- id: scenes/recursive_alias.yaml
  class: syntax / encoding
  file: scenes/recursive_alias.yaml
  cli: *id001
  exit: 2
  message: alias
- id: scenes/unknown_tag.yaml
  class: syntax / encoding
  file: scenes/unknown_tag.yaml
  cli: *id001
  exit: 2
  message: cannot parse
- id: scenes/dup_top.yaml
  class: duplicate key
  file: scenes/dup_top.yaml
  cli: *id001
  exit: 2
  message: bead_width
- id: scenes/dup_workspace.yaml
  class: duplicate key
  file: scenes/dup_workspace.yaml
  cli: *id001
  exit: 2
  message: width
- id: scenes/dup_structure.yaml
  class: duplicate key
  file: scenes/dup_structure.yaml
  cli: *id001
  exit: 2
  message: kind
- id: scenes/dup_key.json
  class: duplicate key
  file: scenes/dup_key.json
  cli: *id001
  exit: 2
  message: bead_width
- id: toolpaths/dup_key.json
  class: duplicate key
  file: toolpaths/dup_key.json
  cli: &id004
  - export
  - '{file}'
  - --output
  - '{out}/print.gcode'
  exit: 2
  message: format
- id: scenes/dup_nested_block.yaml
  class: duplicate key
  file: scenes/dup_nested_block.yaml
  cli: *id001
  exit: 2
  message: height
- id: scenes/bool_bead_width.yaml
  class: a bool as a number
  file: scenes/bool_bead_width.yaml
  cli: *id001
  exit: 2
  message: bead_width
- id: scenes/bool_clearance.yaml
  class: a bool as a number
  file: scenes/bool_clearance.yaml
  cli: *id001
  exit: 2
  message: clearance
- id: scenes/bool_width.yaml
  class: a bool as a number
  file: scenes/bool_width.yaml
  cli: *id001
  exit: 2
  message: workspace.width
- id: scenes/bool_vertex.yaml
  class: a bool as a number
  file: scenes/bool_vertex.yaml
  cli: *id001
  exit: 2
  message: structure.vertices[0][0]
- id: scenes/bool_radius.yaml
  class: a bool as a number
  file: scenes/bool_radius.yaml
  cli: *id001
  exit: 2
  message: obstacles.circles[0][2]
- id: scenes/bool_seed.yaml
  class: a bool as a number
  file: scenes/bool_seed.yaml
  cli: *id001
  exit: 2
  message: planner.seed
- id: scenes/bool_param.yaml
  class: a bool as a number
  file: scenes/bool_param.yaml
  cli: *id001
  exit: 2
  message: planner.params
- id: scenes/bool_bead_width.json
  class: a bool as a number
  file: scenes/bool_bead_width.json
  cli: *id001
  exit: 2
  message: bead_width
- id: scenes/str_bead_width.yaml
  class: wrong type / shape
  file: scenes/str_bead_width.yaml
  cli: *id001
  exit: 2
  message: bead_width
- id: scenes/list_workspace.yaml
  class: wrong type / shape
  file: scenes/list_workspace.yaml
  cli: *id001
  exit: 2
  message: workspace
- id: scenes/str_structure.yaml
  class: wrong type / shape
  file: scenes/str_structure.yaml
  cli: *id001
  exit: 2
  message: structure
- id: scenes/str_vertices.yaml
  class: wrong type / shape
  file: scenes/str_vertices.yaml
  cli: *id001
  exit: 2
  message: structure.vertices
- id: scenes/vertex_three.yaml
  class: wrong type / shape
  file: scenes/vertex_three.yaml
  cli: *id001
  exit: 2
  message: structure.vertices[0]
- id: scenes/circle_two.yaml
  class: wrong type / shape
  file: scenes/circle_two.yaml
  cli: *id001
  exit: 2
  message: obstacles.circles[0]
- id: scenes/circle_four.yaml
  class: wrong type / shape
  file: scenes/circle_four.yaml
  cli: *id001
  exit: 2
  message: obstacles.circles[0]
- id: scenes/circle_str.yaml
  class: wrong type / shape
  file: scenes/circle_str.yaml
  cli: *id001
  exit: 2
  message: obstacles.circles[0][0]
- id: scenes/circles_map.yaml
  class: wrong type / shape
  file: scenes/circles_map.yaml
  cli: *id001
  exit: 2
  message: obstacles.circles
- id: scenes/polygon_two.yaml
  class: wrong type / shape
  file: scenes/polygon_two.yaml
  cli: *id001
  exit: 2
  message: obstacles.polygons[0]
- id: scenes/polygon_point3.yaml
  class: wrong type / shape
  file: scenes/polygon_point3.yaml
  cli: *id001
  exit: 2
  message: obstacles.polygons[0][0]
- id: scenes/kind_triangle.yaml
  class: wrong type / shape
  file: scenes/kind_triangle.yaml
  cli: *id001
  exit: 2
  message: structure.kind
- id: scenes/name_list.yaml
  class: wrong type / shape
  file: scenes/name_list.yaml
  cli: *id001
  exit: 2
  message: name
- id: scenes/meta_list.yaml
  class: wrong type / shape
  file: scenes/meta_list.yaml
  cli: *id001
  exit: 2
  message: meta
- id: scenes/planner_str.yaml
  class: wrong type / shape
  file: scenes/planner_str.yaml
  cli: *id001
  exit: 2
  message: planner
- id: scenes/seed_float.yaml
  class: wrong type / shape
  file: scenes/seed_float.yaml
  cli: *id001
  exit: 2
  message: planner.seed
- id: scenes/circle_str.json
  class: wrong type / shape
  file: scenes/circle_str.json
  cli: *id001
  exit: 2
  message: obstacles.circles[0][0]
- id: scenes/bead_width_zero.yaml
  class: out of range
  file: scenes/bead_width_zero.yaml
  cli: *id001
  exit: 2
  message: bead_width
- id: scenes/bead_width_negative.yaml
  class: out of range
  file: scenes/bead_width_negative.yaml
  cli: *id001
  exit: 2
  message: bead_width
- id: scenes/bead_width_nan.yaml
  class: out of range
  file: scenes/bead_width_nan.yaml
  cli: *id001
  exit: 2
  message: bead_width
- id: scenes/bead_width_inf.yaml
  class: out of range
  file: scenes/bead_width_inf.yaml
  cli: *id001
  exit: 2
  message: bead_width
- id: scenes/bead_width_1e400.yaml
  class: out of range
  file: scenes/bead_width_1e400.yaml
  cli: *id001
  exit: 2
  message: bead_width
- id: scenes/clearance_negative.yaml
  class: out of range
  file: scenes/clearance_negative.yaml
  cli: *id001
  exit: 2
  message: clearance
- id: scenes/width_zero.yaml
  class: out of range
  file: scenes/width_zero.yaml
  cli: *id001
  exit: 2
  message: workspace.width
- id: scenes/height_negative.yaml
  class: out of range
  file: scenes/height_negative.yaml
  cli: *id001
  exit: 2
  message: workspace.height
- id: scenes/radius_negative.yaml
  class: out of range
  file: scenes/radius_negative.yaml
  cli: *id001
  exit: 2
  message: obstacles.circles[0][2]
- id: scenes/vertex_outside.yaml
  class: out of range
  file: scenes/vertex_outside.yaml
  cli: *id001
  exit: 2
  message: vertices[1]
- id: scenes/vertex_negative.yaml
  class: out of range
  file: scenes/vertex_negative.yaml
  cli: *id001
  exit: 2
  message: vertices[0]
- id: scenes/vertex_repeated.yaml
  class: out of range
  file: scenes/vertex_repeated.yaml
  cli: *id001
  exit: 2
  message: vertices[1]
- id: scenes/one_vertex.yaml
  class: out of range
  file: scenes/one_vertex.yaml
  cli: *id001
  exit: 2
  message: vertices
- id: scenes/closed_two.yaml
  class: out of range
  file: scenes/closed_two.yaml
  cli: *id001
  exit: 2
  message: vertices
- id: scenes/seed_negative.yaml
  class: out of range
  file: scenes/seed_negative.yaml
  cli: *id001
  exit: 2
  message: planner.seed
- id: scenes/seed_2_64.yaml
  class: out of range
  file: scenes/seed_2_64.yaml
  cli: *id001
  exit: 2
  message: planner.seed
- id: scenes/grid_size_negative.yaml
  class: out of range
  file: scenes/grid_size_negative.yaml
  cli: *id001
  exit: 2
  message: grid_size
- id: scenes/grid_size_tiny.yaml
  class: out of range
  file: scenes/grid_size_tiny.yaml
  cli: *id001
  exit: 2
  message: grid_size
- id: scenes/vertex_outside.json
  class: out of range
  file: scenes/vertex_outside.json
  cli: *id001
  exit: 2
  message: vertices[1]
- id: scenes/polygon_after_circles_bad.yaml
  class: out of range
  file: scenes/polygon_after_circles_bad.yaml
  cli: *id001
  exit: 2
  message: obstacles.polygons[0]
- id: scenes/unknown_top.yaml
  class: unknown / missing key
  file: scenes/unknown_top.yaml
  cli: *id001
  exit: 2
  message: obstacle
- id: scenes/unknown_workspace.yaml
  class: unknown / missing key
  file: scenes/unknown_workspace.yaml
  cli: *id001
  exit: 2
  message: workspace.depth
- id: scenes/unknown_structure.yaml
  class: unknown / missing key
  file: scenes/unknown_structure.yaml
  cli: *id001
  exit: 2
  message: structure.closed
- id: scenes/unknown_obstacles.yaml
  class: unknown / missing key
  file: scenes/unknown_obstacles.yaml
  cli: *id001
  exit: 2
  message: obstacles.boxes
- id: scenes/missing_workspace.yaml
  class: unknown / missing key
  file: scenes/missing_workspace.yaml
  cli: *id001
  exit: 2
  message: workspace
- id: scenes/missing_structure.yaml
  class: unknown / missing key
  file: scenes/missing_structure.yaml
  cli: *id001
  exit: 2
  message: structure
- id: scenes/missing_vertices.yaml
  class: unknown / missing key
  file: scenes/missing_vertices.yaml
  cli: *id001
  exit: 2
  message: structure.vertices
- id: scenes/missing_height.yaml
  class: unknown / missing key
  file: scenes/missing_height.yaml
  cli: *id001
  exit: 2
  message: workspace.height
- id: scenes/planner_unknown.yaml
  class: unknown / missing key
  file: scenes/planner_unknown.yaml
  cli: *id001
  exit: 2
  message: rrtx
- id: scenes/param_unknown.yaml
  class: unknown / missing key
  file: scenes/param_unknown.yaml
  cli: *id001
  exit: 2
  message: gridsize
- id: settings/tpl_attribute.yaml
  class: template
  file: settings/tpl_attribute.yaml
  cli: &id002
  - export
  - '{toolpath}'
  - --settings
  - '{file}'
  - --output
  - '{out}/print.gcode'
  exit: 2
  message: '{name.foo}'
- id: settings/tpl_class.yaml
  class: template
  file: settings/tpl_class.yaml
  cli: *id002
  exit: 2
  message: '{name.__class__}'
- id: settings/tpl_dunder.yaml
  class: template
  file: settings/tpl_dunder.yaml
  cli: *id002
  exit: 2
  message: '{__class__}'
- id: settings/tpl_positional.yaml
  class: template
  file: settings/tpl_positional.yaml
  cli: *id002
  exit: 2
  message: '{0}'
- id: settings/tpl_empty.yaml
  class: template
  file: settings/tpl_empty.yaml
  cli: *id002
  exit: 2
  message: gcode.start
- id: settings/tpl_index.yaml
  class: template
  file: settings/tpl_index.yaml
  cli: *id002
  exit: 2
  message: '{name[0]}'
- id: settings/tpl_unclosed.yaml
  class: template
  file: settings/tpl_unclosed.yaml
  cli: *id002
  exit: 2
  message: gcode.start
- id: settings/tpl_stray_close.yaml
  class: template
  file: settings/tpl_stray_close.yaml
  cli: *id002
  exit: 2
  message: gcode.start
- id: settings/tpl_bad_spec.yaml
  class: template
  file: settings/tpl_bad_spec.yaml
  cli: *id002
  exit: 2
  message: gcode.start
- id: settings/tpl_str_spec.yaml
  class: template
  file: settings/tpl_str_spec.yaml
  cli: *id002
  exit: 2
  message: gcode.start
- id: settings/tpl_nested.yaml
  class: template
  file: settings/tpl_nested.yaml
  cli: *id002
  exit: 2
  message: gcode.start
- id: settings/tpl_unknown.yaml
  class: template
  file: settings/tpl_unknown.yaml
  cli: *id002
  exit: 2
  message: '{speed}'
- id: settings/tpl_end_attribute.yaml
  class: template
  file: settings/tpl_end_attribute.yaml
  cli: *id002
  exit: 2
  message: '{top_z.real}'
- id: settings/bool_layer_height.yaml
  class: a bool as a number
  file: settings/bool_layer_height.yaml
  cli: *id002
  exit: 2
  message: layer_height
- id: settings/bool_layers.yaml
  class: a bool as a number
  file: settings/bool_layers.yaml
  cli: *id002
  exit: 2
  message: layers
- id: settings/bool_speed.yaml
  class: a bool as a number
  file: settings/bool_speed.yaml
  cli: *id002
  exit: 2
  message: print_speed
- id: settings/bool_decimals.yaml
  class: a bool as a number
  file: settings/bool_decimals.yaml
  cli: *id002
  exit: 2
  message: gcode.xy_decimals
- id: settings/bool_krl_base.yaml
  class: a bool as a number
  file: settings/bool_krl_base.yaml
  cli: *id002
  exit: 2
  message: krl.base
- id: settings/bool_zone.yaml
  class: a bool as a number
  file: settings/bool_zone.yaml
  cli: *id002
  exit: 2
  message: rapid.zone_fraction
- id: settings/travel_speed_1e308.yaml
  class: out of range
  file: settings/travel_speed_1e308.yaml
  cli: *id002
  exit: 2
  message: travel_speed
- id: settings/print_speed_zero.yaml
  class: out of range
  file: settings/print_speed_zero.yaml
  cli: *id002
  exit: 2
  message: print_speed
- id: settings/layer_height_negative.yaml
  class: out of range
  file: settings/layer_height_negative.yaml
  cli: *id002
  exit: 2
  message: layer_height
- id: settings/layers_zero.yaml
  class: out of range
  file: settings/layers_zero.yaml
  cli: *id002
  exit: 2
  message: layers
- id: settings/layers_float.yaml
  class: out of range
  file: settings/layers_float.yaml
  cli: *id002
  exit: 2
  message: layers
- id: settings/layers_and_wall.yaml
  class: out of range
  file: settings/layers_and_wall.yaml
  cli: *id002
  exit: 2
  message: layers
- id: settings/wall_not_multiple.yaml
  class: out of range
  file: settings/wall_not_multiple.yaml
  cli: *id002
  exit: 2
  message: wall_height
- id: settings/quaternion_norm.yaml
  class: out of range
  file: settings/quaternion_norm.yaml
  cli: *id002
  exit: 2
  message: rapid.quaternion
- id: settings/rapid_module_name.yaml
  class: out of range
  file: settings/rapid_module_name.yaml
  cli: *id002
  exit: 2
  message: rapid.module
- id: settings/krl_base_99.yaml
  class: out of range
  file: settings/krl_base_99.yaml
  cli: *id002
  exit: 2
  message: krl.base
- id: settings/e_decimals_3.yaml
  class: out of range
  file: settings/e_decimals_3.yaml
  cli: *id002
  exit: 2
  message: gcode.e_decimals
- id: settings/diameter_nan.yaml
  class: out of range
  file: settings/diameter_nan.yaml
  cli: *id002
  exit: 2
  message: feedstock.diameter
- id: settings/z_offset_huge.yaml
  class: out of range
  file: settings/z_offset_huge.yaml
  cli: *id002
  exit: 2
  message: z_offset
- id: settings/arc_tolerance_zero.yaml
  class: out of range
  file: settings/arc_tolerance_zero.yaml
  cli: *id002
  exit: 2
  message: arc_tolerance
- id: settings/unknown_top.yaml
  class: unknown / missing key
  file: settings/unknown_top.yaml
  cli: *id002
  exit: 2
  message: speed
- id: settings/unknown_nested.yaml
  class: unknown / missing key
  file: settings/unknown_nested.yaml
  cli: *id002
  exit: 2
  message: gcode.arc
- id: settings/base_unknown.yaml
  class: unknown / missing key
  file: settings/base_unknown.yaml
  cli: *id002
  exit: 2
  message: base
- id: settings/base_number.yaml
  class: unknown / missing key
  file: settings/base_number.yaml
  cli: *id002
  exit: 2
  message: base
- id: settings/e_mode_bad.yaml
  class: unknown / missing key
  file: settings/e_mode_bad.yaml
  cli: *id002
  exit: 2
  message: gcode.e_mode
- id: settings/feedstock_kind_bad.yaml
  class: unknown / missing key
  file: settings/feedstock_kind_bad.yaml
  cli: *id002
  exit: 2
  message: feedstock.kind
- id: settings/top_list.yaml
  class: syntax / encoding
  file: settings/top_list.yaml
  cli: *id002
  exit: 2
  message: settings
- id: settings/unclosed.yaml
  class: syntax / encoding
  file: settings/unclosed.yaml
  cli: *id002
  exit: 2
  message: cannot parse
- id: settings/latin1.yaml
  class: syntax / encoding
  file: settings/latin1.yaml
  cli: *id002
  exit: 2
  message: UTF-8
- id: settings/dup_key.yaml
  class: duplicate key
  file: settings/dup_key.yaml
  cli: *id002
  exit: 2
  message: layers
- id: settings/dup_nested.yaml
  class: duplicate key
  file: settings/dup_nested.yaml
  cli: *id002
  exit: 2
  message: e_mode
- id: studies/seeds_billion.yaml
  class: out of range
  file: studies/seeds_billion.yaml
  cli: &id003
  - study
  - run
  - '{file}'
  - --out
  - '{out}'
  - --executor
  - serial
  - --no-progress
  - --no-report
  exit: 2
  message: seeds
- id: studies/seeds_zero.yaml
  class: out of range
  file: studies/seeds_zero.yaml
  cli: *id003
  exit: 2
  message: seeds
- id: studies/seeds_negative.yaml
  class: out of range
  file: studies/seeds_negative.yaml
  cli: *id003
  exit: 2
  message: seeds
- id: studies/seed_start_negative.yaml
  class: out of range
  file: studies/seed_start_negative.yaml
  cli: *id003
  exit: 2
  message: seed_start
- id: studies/seed_start_2_64.yaml
  class: out of range
  file: studies/seed_start_2_64.yaml
  cli: *id003
  exit: 2
  message: seed_start
- id: studies/seed_start_overflow.yaml
  class: out of range
  file: studies/seed_start_overflow.yaml
  cli: *id003
  exit: 2
  message: seed_start
- id: studies/sweep_seeds_billion.yaml
  class: out of range
  file: studies/sweep_seeds_billion.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].seeds
- id: studies/repetitions_zero.yaml
  class: out of range
  file: studies/repetitions_zero.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].repetitions
- id: studies/repetitions_million.yaml
  class: out of range
  file: studies/repetitions_million.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].repetitions
- id: studies/count_negative.yaml
  class: out of range
  file: studies/count_negative.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].counts[0]
- id: studies/count_huge.yaml
  class: out of range
  file: studies/count_huge.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].counts[0]
- id: studies/time_limit_zero.yaml
  class: out of range
  file: studies/time_limit_zero.yaml
  cli: *id003
  exit: 2
  message: time_limit
- id: studies/near_success_one.yaml
  class: out of range
  file: studies/near_success_one.yaml
  cli: *id003
  exit: 2
  message: near_success
- id: studies/too_many_trials.yaml
  class: too big / too deep
  file: studies/too_many_trials.yaml
  cli: *id003
  exit: 2
  message: seeds
- id: studies/param_out_of_range.yaml
  class: out of range
  file: studies/param_out_of_range.yaml
  cli: *id003
  exit: 2
  message: grid_size
- id: studies/seeds_bool.yaml
  class: a bool as a number
  file: studies/seeds_bool.yaml
  cli: *id003
  exit: 2
  message: seeds
- id: studies/time_limit_bool.yaml
  class: a bool as a number
  file: studies/time_limit_bool.yaml
  cli: *id003
  exit: 2
  message: time_limit
- id: studies/param_bool.yaml
  class: a bool as a number
  file: studies/param_bool.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].params.grid_size
- id: studies/count_bool.yaml
  class: a bool as a number
  file: studies/count_bool.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].counts[0]
- id: studies/grid_bool.yaml
  class: a bool as a number
  file: studies/grid_bool.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].grid.grid_size[0]
- id: studies/seed_start_float.yaml
  class: wrong type / shape
  file: studies/seed_start_float.yaml
  cli: *id003
  exit: 2
  message: seed_start
- id: studies/top_list.yaml
  class: wrong type / shape
  file: studies/top_list.yaml
  cli: *id003
  exit: 2
  message: study
- id: studies/sweeps_empty.yaml
  class: wrong type / shape
  file: studies/sweeps_empty.yaml
  cli: *id003
  exit: 2
  message: sweeps
- id: studies/name_pattern.yaml
  class: wrong type / shape
  file: studies/name_pattern.yaml
  cli: *id003
  exit: 2
  message: name
- id: studies/planners_str.yaml
  class: wrong type / shape
  file: studies/planners_str.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].planners
- id: studies/counts_and_cases.yaml
  class: wrong type / shape
  file: studies/counts_and_cases.yaml
  cli: *id003
  exit: 2
  message: sweeps[0]
- id: studies/counts_empty.yaml
  class: wrong type / shape
  file: studies/counts_empty.yaml
  cli: *id003
  exit: 2
  message: sweeps[0]
- id: studies/grid_empty.yaml
  class: wrong type / shape
  file: studies/grid_empty.yaml
  cli: *id003
  exit: 2
  message: grid.grid_size
- id: studies/structure_bad.yaml
  class: wrong type / shape
  file: studies/structure_bad.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].structures[0]
- id: studies/planner_unknown.yaml
  class: unknown / missing key
  file: studies/planner_unknown.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].planners[0]
- id: studies/param_unknown.yaml
  class: unknown / missing key
  file: studies/param_unknown.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].params.gridsize
- id: studies/x_unknown.yaml
  class: unknown / missing key
  file: studies/x_unknown.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].x
- id: studies/oracle_unknown.yaml
  class: unknown / missing key
  file: studies/oracle_unknown.yaml
  cli: *id003
  exit: 2
  message: oracle
- id: studies/unknown_key.yaml
  class: unknown / missing key
  file: studies/unknown_key.yaml
  cli: *id003
  exit: 2
  message: seed
- id: studies/derived_unknown_sweep.yaml
  class: unknown / missing key
  file: studies/derived_unknown_sweep.yaml
  cli: *id003
  exit: 2
  message: sweeps[0].counts.of
- id: studies/duplicate_sweep.yaml
  class: unknown / missing key
  file: studies/duplicate_sweep.yaml
  cli: *id003
  exit: 2
  message: sweeps[1].name
- id: studies/missing_sweeps.yaml
  class: unknown / missing key
  file: studies/missing_sweeps.yaml
  cli: *id003
  exit: 2
  message: sweeps
- id: studies/dup_key.yaml
  class: duplicate key
  file: studies/dup_key.yaml
  cli: *id003
  exit: 2
  message: seeds
- id: studies/latin1.yaml
  class: syntax / encoding
  file: studies/latin1.yaml
  cli: *id003
  exit: 2
  message: UTF-8
- id: studies/unclosed.yaml
  class: syntax / encoding
  file: studies/unclosed.yaml
  cli: *id003
  exit: 2
  message: cannot parse
- id: toolpaths/not_json.json
  class: syntax / encoding
  file: toolpaths/not_json.json
  cli: *id004
  exit: 2
  message: cannot parse
- id: toolpaths/empty.json
  class: syntax / encoding
  file: toolpaths/empty.json
  cli: *id004
  exit: 2
  message: cannot parse
- id: toolpaths/truncated.json
  class: syntax / encoding
  file: toolpaths/truncated.json
  cli: *id004
  exit: 2
  message: cannot parse
- id: toolpaths/latin1.json
  class: syntax / encoding
  file: toolpaths/latin1.json
  cli: *id004
  exit: 2
  message: UTF-8
- id: toolpaths/top_list.json
  class: syntax / encoding
  file: toolpaths/top_list.json
  cli: *id004
  exit: 2
  message: toolpath
- id: toolpaths/format_wrong.json
  class: wrong type / shape
  file: toolpaths/format_wrong.json
  cli: *id004
  exit: 2
  message: format
- id: toolpaths/format_missing.json
  class: wrong type / shape
  file: toolpaths/format_missing.json
  cli: *id004
  exit: 2
  message: format
- id: toolpaths/legs_missing.json
  class: wrong type / shape
  file: toolpaths/legs_missing.json
  cli: *id004
  exit: 2
  message: legs
- id: toolpaths/legs_dict.json
  class: wrong type / shape
  file: toolpaths/legs_dict.json
  cli: *id004
  exit: 2
  message: legs
- id: toolpaths/leg_not_object.json
  class: wrong type / shape
  file: toolpaths/leg_not_object.json
  cli: *id004
  exit: 2
  message: legs[0]
- id: toolpaths/leg_status_missing.json
  class: wrong type / shape
  file: toolpaths/leg_status_missing.json
  cli: *id004
  exit: 2
  message: legs[0].status
- id: toolpaths/seed_str.json
  class: wrong type / shape
  file: toolpaths/seed_str.json
  cli: *id004
  exit: 2
  message: seed
- id: toolpaths/seed_bool.json
  class: wrong type / shape
  file: toolpaths/seed_bool.json
  cli: *id004
  exit: 2
  message: seed
- id: toolpaths/points_bad.json
  class: wrong type / shape
  file: toolpaths/points_bad.json
  cli: *id004
  exit: 2
  message: legs[0].points[0]
- id: toolpaths/start_three.json
  class: wrong type / shape
  file: toolpaths/start_three.json
  cli: *id004
  exit: 2
  message: legs[0].start
- id: toolpaths/metric_str.json
  class: wrong type / shape
  file: toolpaths/metric_str.json
  cli: *id004
  exit: 2
  message: metrics.length
- id: toolpaths/metric_bool.json
  class: wrong type / shape
  file: toolpaths/metric_bool.json
  cli: *id004
  exit: 2
  message: legs[0].metrics.length
- id: toolpaths/scene_missing.json
  class: wrong type / shape
  file: toolpaths/scene_missing.json
  cli: *id004
  exit: 2
  message: scene
- id: toolpaths/scene_bool_bead.json
  class: wrong type / shape
  file: toolpaths/scene_bool_bead.json
  cli: *id004
  exit: 2
  message: bead_width
- id: toolpaths/runtime_str.json
  class: wrong type / shape
  file: toolpaths/runtime_str.json
  cli: *id004
  exit: 2
  message: legs[0].runtime_s
- id: toolpaths/element_null.json
  class: bad geometry
  file: toolpaths/element_null.json
  cli: *id004
  exit: 2
  message: legs[0].elements[0]
- id: toolpaths/element_kind.json
  class: bad geometry
  file: toolpaths/element_kind.json
  cli: *id004
  exit: 2
  message: legs[0].elements[0]
- id: toolpaths/element_short.json
  class: bad geometry
  file: toolpaths/element_short.json
  cli: *id004
  exit: 2
  message: legs[0].elements[0]
- id: toolpaths/element_off_start.json
  class: bad geometry
  file: toolpaths/element_off_start.json
  cli: *id004
  exit: 2
  message: legs[0].elements[0]
- id: toolpaths/element_gap_end.json
  class: bad geometry
  file: toolpaths/element_gap_end.json
  cli: *id004
  exit: 2
  message: legs[0].elements[0]
- id: toolpaths/element_outside.json
  class: bad geometry
  file: toolpaths/element_outside.json
  cli: *id004
  exit: 2
  message: legs[0].elements[0]
- id: toolpaths/leg_index.json
  class: bad geometry
  file: toolpaths/leg_index.json
  cli: *id004
  exit: 2
  message: legs[0].index
- id: toolpaths/legs_extra.json
  class: bad geometry
  file: toolpaths/legs_extra.json
  cli: *id004
  exit: 2
  message: legs
- id: toolpaths/through_obstacle.json
  class: bad geometry
  file: toolpaths/through_obstacle.json
  cli: *id004
  exit: 2
  message: legs[0].elements[0]
- id: programs/latin1.gcode
  class: syntax / encoding
  file: programs/latin1.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: latin1.gcode
- id: programs/binary.gcode
  class: syntax / encoding
  file: programs/binary.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: binary.gcode
- id: programs/junk_word.gcode
  class: syntax / encoding
  file: programs/junk_word.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: junk_word.gcode:3
- id: programs/axis_no_value.gcode
  class: syntax / encoding
  file: programs/axis_no_value.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: axis_no_value.gcode:4
- id: programs/arc_off_circle.gcode
  class: syntax / encoding
  file: programs/arc_off_circle.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: arc_off_circle.gcode:4
- id: programs/arc_r_small.gcode
  class: syntax / encoding
  file: programs/arc_r_small.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: arc_r_small.gcode:4
- id: programs/empty.csv
  class: syntax / encoding
  file: programs/empty.csv
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: empty.csv
- id: programs/points_bad_json.json
  class: syntax / encoding
  file: programs/points_bad_json.json
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: points_bad_json.json
- id: programs/points_no_list.json
  class: syntax / encoding
  file: programs/points_no_list.json
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: points_no_list.json
- id: programs/rapid_no_proc.mod
  class: syntax / encoding
  file: programs/rapid_no_proc.mod
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: rapid_no_proc.mod
- id: programs/rapid_no_semicolon.mod
  class: syntax / encoding
  file: programs/rapid_no_semicolon.mod
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: rapid_no_semicolon.mod
- id: programs/rapid_unknown_target.mod
  class: syntax / encoding
  file: programs/rapid_unknown_target.mod
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: rapid_unknown_target.mod:3
- id: programs/krl_no_def.src
  class: syntax / encoding
  file: programs/krl_no_def.src
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: krl_no_def.src
- id: programs/krl_unknown_pos.src
  class: syntax / encoding
  file: programs/krl_unknown_pos.src
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: krl_unknown_pos.src:2
- id: programs/unknown_suffix.xyz
  class: syntax / encoding
  file: programs/unknown_suffix.xyz
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: --format
- id: programs/ok_tolerance_nan.gcode
  class: bad option
  file: programs/ok_tolerance_nan.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  - --tolerance
  - nan
  exit: 2
  message: --tolerance
- id: programs/ok_tolerance_negative.gcode
  class: bad option
  file: programs/ok_tolerance_negative.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  - --tolerance
  - '-1'
  exit: 2
  message: --tolerance
- id: programs/ok_tolerance_huge.gcode
  class: bad option
  file: programs/ok_tolerance_huge.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  - --tolerance
  - 1e9
  exit: 2
  message: --tolerance
- id: programs/ok_path_tolerance_nan.gcode
  class: bad option
  file: programs/ok_path_tolerance_nan.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  - --path-tolerance
  - nan
  exit: 2
  message: --path-tolerance
- id: programs/ok_format_bad.gcode
  class: bad option
  file: programs/ok_format_bad.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  - --format
  - step
  exit: 2
  message: format
- id: options/plan_resolution_tiny
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --planner
  - tangent
  - --resolution
  - 1e-9
  exit: 2
  message: resolution
- id: options/plan_resolution_zero
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --resolution
  - '0'
  exit: 2
  message: resolution
- id: options/plan_resolution_nan
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --resolution
  - nan
  exit: 2
  message: resolution
- id: options/plan_time_limit_zero
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --time-limit
  - '0'
  exit: 2
  message: time_limit
- id: options/plan_time_limit_nan
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --time-limit
  - nan
  exit: 2
  message: time_limit
- id: options/plan_seed_negative
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --seed
  - '-1'
  exit: 2
  message: --seed
- id: options/plan_seed_2_64
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --seed
  - '18446744073709551616'
  exit: 2
  message: --seed
- id: options/plan_param_str
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --param
  - grid_size=a
  exit: 2
  message: grid_size
- id: options/plan_param_no_eq
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --param
  - grid_size
  exit: 2
  message: --param
- id: options/plan_param_unknown
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --param
  - gridsize=3
  exit: 2
  message: gridsize
- id: options/plan_planner_unknown
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --planner
  - rrtx
  exit: 2
  message: rrtx
- id: options/plan_smooth_bad
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --smooth
  - zigzag
  exit: 2
  message: smooth
- id: options/plan_fillet_zero
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --smooth
  - fillet
  - --fillet-radius
  - '0'
  exit: 2
  message: fillet_radius
- id: options/plan_n_sample_huge
  class: bad option
  cli:
  - plan
  - '{scene}'
  - --out
  - '{out}'
  - --no-plot
  - --planner
  - prm
  - --param
  - n_sample=1e12
  exit: 2
  message: n_sample
- id: options/plan_missing_scene
  class: bad option
  cli:
  - plan
  - '{out}/nope.yaml'
  - --out
  - '{out}'
  exit: 2
  message: nope.yaml
- id: options/study_workers_negative
  class: bad option
  cli:
  - study
  - run
  - '{study}'
  - --out
  - '{out}'
  - --no-progress
  - --no-report
  - -j
  - '-1'
  exit: 2
  message: workers
- id: options/study_workers_zero
  class: bad option
  cli:
  - study
  - run
  - '{study}'
  - --out
  - '{out}'
  - --no-progress
  - --no-report
  - -j
  - '0'
  exit: 2
  message: workers
- id: options/study_executor_bad
  class: bad option
  cli:
  - study
  - run
  - '{study}'
  - --out
  - '{out}'
  - --no-progress
  - --no-report
  - --executor
  - threads
  exit: 2
  message: executor
- id: options/study_dask_workers_zero
  class: bad option
  cli:
  - study
  - run
  - '{study}'
  - --out
  - '{out}'
  - --no-progress
  - --no-report
  - --dask-workers
  - '0'
  exit: 2
  message: dask_workers
- id: options/study_seeds_huge
  class: bad option
  cli:
  - study
  - run
  - '{study}'
  - --out
  - '{out}'
  - --no-progress
  - --no-report
  - --seeds
  - '1000000000'
  exit: 2
  message: --seeds
- id: options/study_scheduler_bad
  class: bad option
  cli:
  - study
  - run
  - '{study}'
  - --out
  - '{out}'
  - --no-progress
  - --no-report
  - --scheduler
  - http://[bad
  exit: 2
  message: --scheduler
- id: options/scene_paper_count
  class: bad option
  cli:
  - scene
  - paper
  - --count
  - '-1'
  exit: 2
  message: --count
- id: options/scene_paper_seed
  class: bad option
  cli:
  - scene
  - paper
  - --seed
  - '18446744073709551616'
  exit: 2
  message: --seed
- id: options/scene_paper_structure
  class: bad option
  cli:
  - scene
  - paper
  - --structure
  - triangle
  exit: 2
  message: structure
- id: options/export_format_bad
  class: bad option
  cli:
  - export
  - '{toolpath}'
  - --format
  - step
  - --output
  - '{out}/x'
  exit: 2
  message: --format
- id: options/export_settings_missing
  class: bad option
  cli:
  - export
  - '{toolpath}'
  - --settings
  - '{out}/none.yaml'
  - --output
  - '{out}/x'
  exit: 2
  message: none.yaml
- id: options/verify_scene_missing
  class: bad option
  cli:
  - verify
  - '{toolpath}'
  - --scene
  - '{out}/none.yaml'
  exit: 2
  message: none.yaml
- id: generated/scene_alias_bomb
  class: too big / too deep
  generate: alias_bomb_scene
  cli: *id001
  exit: 2
  message: nodes
- id: generated/settings_alias_bomb
  class: too big / too deep
  generate: alias_bomb_settings
  cli: *id002
  exit: 2
  message: nodes
- id: generated/study_alias_bomb
  class: too big / too deep
  generate: alias_bomb_study
  cli: *id003
  exit: 2
  message: nodes
- id: generated/scene_million_circles_yaml
  class: too big / too deep
  generate: million_circles_yaml
  cli: *id001
  exit: 2
  message: scene file
- id: generated/scene_many_circles_nodes
  class: too big / too deep
  generate: many_circles_yaml_nodes
  cli: *id001
  exit: 2
  message: nodes
- id: generated/scene_deep_yaml
  class: too big / too deep
  generate: deep_yaml
  cli: *id001
  exit: 2
  message: scene
- id: generated/scene_deep_yaml_block
  class: too big / too deep
  generate: deep_yaml_block
  cli: *id001
  exit: 2
  message: nesting
- id: generated/scene_deep_json
  class: too big / too deep
  generate: deep_json
  cli: *id001
  exit: 2
  message: nest
- id: generated/toolpath_deep_json
  class: too big / too deep
  generate: deep_json
  cli: *id004
  exit: 2
  message: nest
- id: generated/scene_many_vertices_json
  class: too big / too deep
  generate: many_vertices_json
  cli: *id001
  exit: 2
  message: structure.vertices
- id: generated/scene_too_many_circles_json
  class: too big / too deep
  generate: too_many_circles_json
  cli: *id001
  exit: 2
  message: obstacles.circles
- id: generated/program_huge_gcode_line
  class: too big / too deep
  generate: huge_gcode_line
  cli: &id007
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: huge.gcode
- id: api/plan_planner_int
  class: API argument
  call: plan_planner_int
  error: InvalidInputError
  field: planner
- id: api/plan_scene_list
  class: API argument
  call: plan_scene_list
  error: InvalidInputError
  field: scene
- id: api/plan_scene_dict
  class: API argument
  call: plan_scene_dict
  error: InvalidInputError
  field: scene
- id: api/plan_seed_negative
  class: API argument
  call: plan_seed_negative
  error: InvalidInputError
  field: seed
- id: api/plan_seed_2_64
  class: API argument
  call: plan_seed_2_64
  error: InvalidInputError
  field: seed
- id: api/plan_seed_float
  class: API argument
  call: plan_seed_float
  error: InvalidInputError
  field: seed
- id: api/plan_seed_bool
  class: API argument
  call: plan_seed_bool
  error: InvalidInputError
  field: seed
- id: api/plan_grid_size_str
  class: API argument
  call: plan_grid_size_str
  error: InvalidInputError
  field: grid_size
- id: api/plan_grid_size_bool
  class: API argument
  call: plan_grid_size_bool
  error: InvalidInputError
  field: grid_size
- id: api/plan_grid_size_list
  class: API argument
  call: plan_grid_size_list
  error: InvalidInputError
  field: grid_size
- id: api/plan_resolution_tiny
  class: API argument
  call: plan_resolution_tiny
  error: ResourceLimitError
  field: resolution
- id: api/plan_resolution_str
  class: API argument
  call: plan_resolution_str
  error: InvalidInputError
  field: resolution
- id: api/plan_time_limit_negative
  class: API argument
  call: plan_time_limit_negative
  error: InvalidInputError
  field: time_limit
- id: api/plan_smooth_int
  class: API argument
  call: plan_smooth_int
  error: InvalidInputError
  field: smooth
- id: api/plan_fillet_str
  class: API argument
  call: plan_fillet_str
  error: InvalidInputError
  field: fillet_radius
- id: api/plan_unknown_planner
  class: API argument
  call: plan_unknown_planner
  error: UnknownPlannerError
  field: planner
- id: api/plan_prm_huge_n_sample
  class: API argument
  call: plan_prm_huge_n_sample
  error: InvalidInputError
  field: n_sample
- id: api/grid_path_float_cells
  class: API argument
  call: grid_path_float_cells
  error: InvalidInputError
  field: start
- id: api/grid_path_str_cell
  class: API argument
  call: grid_path_str_cell
  error: InvalidInputError
  field: start
- id: api/grid_path_three_cell
  class: API argument
  call: grid_path_three_cell
  error: InvalidInputError
  field: goal
- id: api/grid_path_bool_cell
  class: API argument
  call: grid_path_bool_cell
  error: InvalidInputError
  field: start
- id: api/grid_path_huge_cell
  class: API argument
  call: grid_path_huge_cell
  error: InvalidInputError
  field: start
- id: api/grid_path_negative_cell
  class: API argument
  call: grid_path_negative_cell
  error: InvalidInputError
  field: goal
- id: api/grid_path_float_dtype
  class: API argument
  call: grid_path_float_dtype
  error: InvalidInputError
  field: occupancy
- id: api/grid_path_object_dtype
  class: API argument
  call: grid_path_object_dtype
  error: InvalidInputError
  field: occupancy
- id: api/grid_path_str_array
  class: API argument
  call: grid_path_str_array
  error: InvalidInputError
  field: occupancy
- id: api/grid_path_3d
  class: API argument
  call: grid_path_3d
  error: InvalidInputError
  field: occupancy
- id: api/grid_path_1d
  class: API argument
  call: grid_path_1d
  error: InvalidInputError
  field: occupancy
- id: api/grid_path_empty
  class: API argument
  call: grid_path_empty
  error: InvalidInputError
  field: occupancy
- id: api/grid_path_ragged
  class: API argument
  call: grid_path_ragged
  error: InvalidInputError
  field: occupancy
- id: api/grid_path_huge
  class: API argument
  call: grid_path_huge
  error: ResourceLimitError
  field: occupancy
- id: api/grid_path_planner_int
  class: API argument
  call: grid_path_planner_int
  error: InvalidInputError
  field: planner
- id: api/grid_map_huge
  class: API argument
  call: grid_map_huge
  error: ResourceLimitError
  field: occupancy
- id: api/grid_map_complex
  class: API argument
  call: grid_map_complex
  error: InvalidInputError
  field: occupancy
- id: api/grid_map_path_cell
  class: API argument
  call: grid_map_path_cell
  error: InvalidInputError
  field: start
- id: api/env_width_str
  class: API argument
  call: env_width_str
  error: InvalidInputError
  field: width
- id: api/env_clearance_bool
  class: API argument
  call: env_clearance_bool
  error: InvalidInputError
  field: clearance
- id: api/env_circles_shape
  class: API argument
  call: env_circles_shape
  error: InvalidInputError
  field: obstacles.circles
- id: api/env_circles_dtype
  class: API argument
  call: env_circles_dtype
  error: InvalidInputError
  field: obstacles.circles
- id: api/env_polygon_shape
  class: API argument
  call: env_polygon_shape
  error: InvalidInputError
  field: obstacles.polygons[0]
- id: api/env_polygons_str
  class: API argument
  call: env_polygons_str
  error: InvalidInputError
  field: obstacles.polygons
- id: api/env_point_clear_str
  class: API argument
  call: env_point_clear_str
  error: InvalidInputError
  field: x
- id: api/env_arc_distance_none
  class: API argument
  call: env_arc_distance_none
  error: InvalidInputError
  field: r
- id: api/scene_paper_seed_negative
  class: API argument
  call: scene_paper_seed_negative
  error: InvalidInputError
  field: seed
- id: api/scene_paper_seed_2_64
  class: API argument
  call: scene_paper_seed_2_64
  error: InvalidInputError
  field: seed
- id: api/scene_paper_count_str
  class: API argument
  call: scene_paper_count_str
  error: InvalidInputError
  field: count
- id: api/scene_paper_count_huge
  class: API argument
  call: scene_paper_count_huge
  error: InvalidInputError
  field: count
- id: api/scene_paper_structure
  class: API argument
  call: scene_paper_structure
  error: InvalidInputError
  field: structure
- id: api/scene_from_dict_list
  class: API argument
  call: scene_from_dict_list
  error: SceneError
  field: scene
- id: api/scene_from_dict_bool
  class: API argument
  call: scene_from_dict_bool
  error: SceneError
  field: bead_width
- id: api/scene_polygon_after_circles
  class: API argument
  call: scene_polygon_after_circles
  error: InvalidInputError
  field: obstacles.polygons[0]
- id: api/env_polygon_after_circles
  class: API argument
  call: env_polygon_after_circles
  error: InvalidInputError
  field: obstacles.polygons[0]
- id: api/scene_too_many_vertices
  class: API argument
  call: scene_too_many_vertices
  error: SceneError
  field: structure.vertices
- id: api/random_circles_count_str
  class: API argument
  call: random_circles_count_str
  error: InvalidInputError
  field: count
- id: api/random_circles_count_huge
  class: API argument
  call: random_circles_count_huge
  error: InvalidInputError
  field: count
- id: api/random_circles_width_str
  class: API argument
  call: random_circles_width_str
  error: InvalidInputError
  field: width
- id: api/random_circles_seed_float
  class: API argument
  call: random_circles_seed_float
  error: InvalidInputError
  field: seed
- id: api/periodic_spacing_tiny
  class: API argument
  call: periodic_spacing_tiny
  error: ResourceLimitError
  field: spacing
- id: api/periodic_rows_huge
  class: API argument
  call: periodic_rows_huge
  error: ResourceLimitError
  field: rows
- id: api/settings_from_dict_list
  class: API argument
  call: settings_from_dict_list
  error: SettingsError
  field: settings
- id: api/settings_from_dict_bool
  class: API argument
  call: settings_from_dict_bool
  error: SettingsError
  field: layers
- id: api/parse_config_list
  class: API argument
  call: parse_config_list
  error: StudyConfigError
  field: study
- id: api/parse_config_seeds
  class: API argument
  call: parse_config_seeds
  error: StudyConfigError
  field: seeds
- id: api/with_seeds_huge
  class: API argument
  call: with_seeds_huge
  error: StudyConfigError
  field: seeds
- id: api/load_toolpath_missing
  class: API argument
  call: load_toolpath_missing
  error: InvalidInputError
  field: toolpath path
- id: sites/laz_chunk_count.laz
  class: found by fuzzing
  file: sites/laz_chunk_count.laz
  cli: &id005
  - scene
  - import
  - '{file}'
  - --output
  - '{out}/scene.yaml'
  exit: 2
  message: number_of_chunks
- id: sites/laz_chunk_version.laz
  class: found by fuzzing
  file: sites/laz_chunk_version.laz
  cli: *id005
  exit: 2
  message: chunk_table_version
- id: sites/ifc_long_entity.ifc
  class: found by fuzzing
  file: sites/ifc_long_entity.ifc
  cli: *id005
  exit: 2
  message: invalid entity = corrupt
- id: sites/ros_long_origin.yaml
  class: found by fuzzing
  file: sites/ros_long_origin.yaml
  cli: *id005
  exit: 2
  message: origin
- id: programs/huge_move.gcode
  class: found by fuzzing
  file: programs/huge_move.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  - --toolpath
  - '{toolpath}'
  exit: 1
  message: at least 1e+11
- id: programs/x_1e308.gcode
  class: found by fuzzing
  file: programs/x_1e308.gcode
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: 'x_1e308.gcode:5: invalid move'
- id: programs/csv_long_cell.csv
  class: found by fuzzing
  file: programs/csv_long_cell.csv
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  exit: 2
  message: csv_long_cell.csv:3
- id: programs/csv_z_1e23.csv
  class: found by fuzzing
  file: programs/csv_z_1e23.csv
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  - --allow-unchecked
  - --by-layer
  exit: 1
  message: layer 100000
- id: toolpaths/view_goal_missing.json
  class: found by fuzzing
  file: toolpaths/view_goal_missing.json
  cli: &id006
  - view
  - '{file}'
  - --output
  - '{out}/view.html'
  exit: 2
  message: legs[0].goal
- id: api/import_file_unknown_format
  class: found by fuzzing
  call: import_file_unknown_format
  error: InvalidInputError
  field: path
- id: sites/dxf_long_line.dxf
  class: found by fuzzing
  file: sites/dxf_long_line.dxf
  cli: *id005
  exit: 2
  message: not readable DXF
- id: scenes/long_key.json
  class: found by fuzzing
  file: scenes/long_key.json
  cli: *id001
  exit: 2
  message: unknown key
- id: studies/many_bad_planners.yaml
  class: found by fuzzing
  file: studies/many_bad_planners.yaml
  cli: *id003
  exit: 2
  message: more
- id: generated/scene_many_bad_circles
  class: found by fuzzing
  generate: many_bad_circles_json
  cli: *id001
  exit: 2
  message: more
- id: toolpaths/smooth_str.json
  class: found by fuzzing
  file: toolpaths/smooth_str.json
  cli: *id004
  exit: 2
  message: 'invalid smooth = '
- id: toolpaths/smooth_s_str.json
  class: found by fuzzing
  file: toolpaths/smooth_s_str.json
  cli: *id004
  exit: 2
  message: 'invalid legs[0].smooth_s = '
- id: toolpaths/print_smooth_s_list.json
  class: found by fuzzing
  file: toolpaths/print_smooth_s_list.json
  cli: *id004
  exit: 2
  message: plans[0].legs[0].smooth_s
- id: toolpaths/view_element_int.json
  class: found by fuzzing
  file: toolpaths/view_element_int.json
  cli: *id006
  exit: 2
  message: invalid legs[0].elements[0] = -1
- id: generated/program_repeated_block
  class: found by fuzzing
  generate: repeated_gcode_block
  cli: *id007
  exit: 1
  message: maybe more
- id: generated/program_piled_moves
  class: found by fuzzing
  generate: piled_gcode_moves
  cli:
  - verify
  - '{file}'
  - --scene
  - '{scene}'
  - --by-layer
  - --layer-height
  - '10'
  - --allow-unchecked
  exit: 2
  message: 'invalid moves = '
