// phasemesh/internal/parameters_interface.h -- the list of phasemesh's own
// named parameters, as an X-macro: PHASEMESH_add_named_parameter(tag type,
// tag value, function name). Included by phasemesh/named_function_parameters.h
// with a definition of the macro; never include it anywhere else.
//
// Rules (see doc/named_parameters.md): a name that CGAL already has
// (random_seed, number_of_iterations, verbose, visitor, geom_traits,
// vertex_point_map, vertex_is_constrained_map, ...) is reused from CGAL and
// never added here; only new meanings get a new name.

// Grid construction (phasemesh/grid_skeleton.h)
PHASEMESH_add_named_parameter(element_shape_t, element_shape, element_shape)
PHASEMESH_add_named_parameter(arrangement_t, arrangement, arrangement)
PHASEMESH_add_named_parameter(periodicity_t, periodicity, periodicity)

// Property maps of the skeleton (phasemesh/skeleton.h)
PHASEMESH_add_named_parameter(vertex_pinned_t, vertex_pinned, vertex_pinned_map)
PHASEMESH_add_named_parameter(vertex_mobility_t, vertex_mobility, vertex_mobility_map)

// Skeleton checks (phasemesh/is_valid_skeleton.h)
PHASEMESH_add_named_parameter(illegal_elements_allowed_t, illegal_elements_allowed, illegal_elements_allowed)

// Refinement (phasemesh/refine.h)
PHASEMESH_add_named_parameter(refinement_targets_t, refinement_targets, refinement_targets)
PHASEMESH_add_named_parameter(divider_t, divider, divider)
PHASEMESH_add_named_parameter(minlength_t, minlength, minlength)
PHASEMESH_add_named_parameter(rule_set_t, rule_set, rule_set)

// Refinement of 3D skeletons (phasemesh/refine_3.h); refinement_targets and alpha as above
PHASEMESH_add_named_parameter(refinement_criterion_t, refinement_criterion, refinement_criterion)
PHASEMESH_add_named_parameter(min_distance_t, min_distance, min_distance)

// Energies (phasemesh/energy.h)
PHASEMESH_add_named_parameter(alpha_t, alpha, alpha)

// Modifiers (phasemesh/anneal.h, smooth.h, snap_nodes.h, relax.h, ...)
PHASEMESH_add_named_parameter(node_targets_t, node_targets, node_targets)
PHASEMESH_add_named_parameter(acceptance_criterion_t, acceptance_criterion, acceptance_criterion)
PHASEMESH_add_named_parameter(iteration_control_t, iteration_control, iteration_control)
PHASEMESH_add_named_parameter(temperature_t, temperature, temperature)
PHASEMESH_add_named_parameter(delta_t, delta, delta)
PHASEMESH_add_named_parameter(element_targets_t, element_targets, element_targets)
PHASEMESH_add_named_parameter(split_method_t, split_method, split_method)
PHASEMESH_add_named_parameter(rationalizers_t, rationalizers, rationalizers)
PHASEMESH_add_named_parameter(gamma_t, gamma, gamma)

// The 3D node movers (phasemesh/anneal_3.h, smooth_3.h); the others as above
PHASEMESH_add_named_parameter(float_positions_t, float_positions, float_positions)

// The automatic skeleton (phasemesh/auto_skeleton.h)
PHASEMESH_add_named_parameter(maxscale_t, maxscale, maxscale)
PHASEMESH_add_named_parameter(minscale_t, minscale, minscale)
PHASEMESH_add_named_parameter(threshold_t, threshold, threshold)
PHASEMESH_add_named_parameter(units_t, units, units)
PHASEMESH_add_named_parameter(auto_steps_t, auto_steps, auto_steps)
PHASEMESH_add_named_parameter(report_homogeneity_t, report_homogeneity, report_homogeneity)

// The image mesh (phasemesh/mesh_image.h); units as above
PHASEMESH_add_named_parameter(homogeneity_t, homogeneity, homogeneity)
PHASEMESH_add_named_parameter(min_angle_t, min_angle, min_angle)
PHASEMESH_add_named_parameter(max_size_t, max_size, max_size)
PHASEMESH_add_named_parameter(quads_t, quads, quads)

// The volume mesh (phasemesh/mesh_volume_3.h); homogeneity, max_size and units as above
PHASEMESH_add_named_parameter(min_dihedral_t, min_dihedral, min_dihedral)
PHASEMESH_add_named_parameter(move_nodes_t, move_nodes, move_nodes)

// The Mesh_2 baseline (phasemesh/mesh_2_baseline.h); max_size and units as above
PHASEMESH_add_named_parameter(shape_bound_t, shape_bound, shape_bound)
PHASEMESH_add_named_parameter(simplification_tolerance_t, simplification_tolerance, simplification_tolerance)
