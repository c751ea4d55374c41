# The full hypoid study (the default of `make study`).
# Every key is described, with units and allowed range, in config/schema/*.schema.yaml.
# Gear data live in config/cases/; this file holds the numerical settings of each stage.
results: results
spur:
  case: config/cases/spur_verification.yaml
  fe:
    n_teeth: 3
    thickness_elements: 4
    height_elements: 10
    neck_elements: 2
    rim_elements: 4
    face_elements: 8
    neck_depth: 1.0
    refinement: 1.0
    smoothing: 200
    patch_profile: 0.25
    patch_face: 0.5
    element: hex27
    solver: auto
    intorder: 8
    clamp_cut_faces: true
    full_gear_correction: 0.5
  geometry:
    n_root: 8
    n_fillet: 32
    n_involute: 48
    n_profile: 61
    n_face: 21
    sap_margin: 0.1
    inertia_points: 800
  ltca:
    loads: [1, 10, 100, 200, 300]
    n_roll: 60
    cycles: 2
    n_pairs: 3
    separation_cutoff: 2.0e-05
    cell_samples: [7, 1]
    cell_gap: mean
    single_pair_stiffness: true
    contact_near: 3
    reference_pinion_speed: 104.71975511965977
  verify:
    torque: 210.0
    alternation_torque: null
    min_load_share: 0.01
    path_points: 201
    n_figure_cycles: 2
    plane_strain: false
    roll_offset: 0.0
    coupling:
      plane: stress
      refinement: 1.0
      n_radii: 13
      patch: 0.25
      convergence: true
    limits:
      mesh_relative_difference: 0.15
      ky_correlation: 0.95
      ky_mean_difference: 0.2
      alternation_error: 0.02
      convergence: 0.03
hypoid:
  case: config/cases/hypoid_truck.yaml
  fe:
    side: drive
    n_teeth: 7
    max_offset: 2
    element: hex27
    refinement: 1.0
    mesh:
      thickness: 3
      height: 8
      space: 1
      rim: 3
      face: 8
    patch:
      profile: 0.25
      face: 0.5
    fillet_max_slope: 75.0
    clamp_cut_faces: true
    full_ring_correction: 0.5
    quadrature_order: 8
    pinion:
      support_radius_ratio: 0.6
      full_ring: true
    gear:
      full_ring: false
  geometry:
    # LTCA grids, 41 x 61 nodes (profile x face): the FE load points, and the contact cells
    # before hypoid.ltca.contact_refinement. The grid-convergence study in docs/ltca_hypoid.md
    # (benchmarks/ltca_hypoid_grid.py, 21 x 31 ... 61 x 91) shows a cell-size error of the mean
    # TVMS against the extrapolation to zero cell size: at 2000 N m +17 % on 21 x 31 cells, +11 %
    # on 41 x 61 (+33 % at 30 N m)
    gear_grid:
      nu: 41
      nv: 61
    pinion_grid:
      nu: 41
      nv: 61
    root_margin: 0.03
    synthesis_iterations: 3
    tca:
      points_per_pitch: 24
      range_pitches: 1.2
      cycles: 2
      samples_per_cycle: 64
      ellipse_every: 2
      elastic_approach: 6.32
      gap_field_points: 5
    assembly_errors:
      dE: 0.0
      dP: 0.0
      dG: 0.0
      dSigma: 0.0
    sensitivity:
      length_step: 0.1
      angle_step: 0.05
  ltca:
    loads: [30, 100, 250, 500, 750, 1000, 1500, 2000, 3000, 4000, 5000, 6000]
    n_roll: 60
    n_pairs: 5
    side: drive
    separation_cutoff: 3.0e-05
    # contact cells 81 x 61, half as wide across the profile as the grid's; with cell_gap mean
    # (below) their mean TVMS lies 2.3 % (30 N m) to 0.2 % (6000 N m) above that of cells twice
    # as fine along the face, which would cost 14 s per load case against the 10 s target
    # (docs/ltca_hypoid.md, "Grid convergence"; docs/ltca.md, "Cell gap")
    contact_refinement: [2, 1]
    # 0: the grid's tributary boxes; "auto": cells sheared along the contact line (TVMS 2-8 %
    # nearer the zero-cell limit, weaker light-load CED check; docs/ltca_hypoid.md, "Cells along
    # the contact line")
    contact_cell_shear: 0
    # mean: a cell closes on the mean gap of its box (TVMS of these cells within 0.2-2.3 % of
    # cells twice as fine); closest: when its closest point touches (+5 to +30 %, fewer
    # positions beyond 2 % in the per-pair CED check); docs/ltca.md, "Cell gap"
    cell_gap: mean
    contact_near: 3
    single_pair: false
    kkt_tolerance: 1.0e-08
    edge_share_threshold: 0.001
  verify:
    enabled: true
    refinement: 1.5
    load: 2000
    tvms_tolerance: 0.03
    reciprocity_tolerance: 0.01
  figures:                # notebook 05: each load must be one of ltca.loads
    cycle_load: 4000      # EMP and cycle figures (the paper's Figs. 6-7)
    pressure_load: 4000
    pressure_positions: []   # roll indices; [] = the four quarters of the cycle
    pattern_loads: []        # [] = every load
fourier:
  meshing: hypoid
  max_order: 12
  selection:
    rule: r2_threshold
    r2_threshold: 0.999
    fallback: adjusted_r2_max   # when no order reaches the threshold (docs/fourier.md)
  kept_orders: [2, 8]
  plot_loads: [500, 1000, 2000]
dynamics:
  loads:
    spur: [105, 210, 315]
    hypoid: [500, 1000, 2000]
  backlash: 7.2e-05
  length_scale: null
  zeta: 0.06
  te_excitation: loaded   # loaded | unloaded | none (docs/dynamics.md: the paper's loaded TE)
  phase: 0.0
  members: {}
  bearings:
    pinion_radial: 1000000000.0
    pinion_axial: 500000000.0
    gear_radial: 1000000000.0
    gear_axial: 500000000.0
    damping_ratio: 0.02
  transient: 500
  sampled: 200
  integrator:
    rtol: 1.0e-08
    atol: 1.0e-10
    lle: true
    lle_d0: 1.0e-06
    lle_settle: 50
    linear_map: true
  classification:
    lle_tol: 0.005
    period_tol: 1.0e-06
    relaxed_tol: 0.001
    k_threshold: 0.5
    extensions: 2           # an unresolved point is integrated on up to twice ...
    extension_periods: 1000 # ... by 1000 + sampled periods (docs/dynamics.md, "Classification")
  sweeps:
    omega:
      range:
        start: 0.05
        stop: 2.0
        points: 800
      chunks: 8
      orders: [2, 8, selected]
    damping:
      range:
        start: 0.005
        stop: 0.2
        points: 200
      omega_h: 0.9
      chunks: 2
      orders: [selected]
    backlash:
      # where the paper's transition to chaos with growing backlash is: light load, omega_h in the
      # middle of the 30 N m chaotic band of the regime map at zeta = 0.06 (omega_h 1.46-1.51 at
      # zeta 0.056, 1.48-1.51 at 0.064; docs/dynamics.md); 500 N m for contrast; up to 80 um so
      # that the nominal backlash (72 um) lies in the sweep, at the former 0.25 um spacing
      range:
        start: 0.0
        stop: 8.0e-05
        points: 320
      omega_h: 1.49
      chunks: 2
      orders: [selected]
      loads: [30, 500]
    regime:
      omega:
        start: 0.05
        stop: 2.0
        points: 120
      zeta:
        start: 0.005
        stop: 0.2
        points: 24
      chunks: 4
      orders: [selected]
      loads: [30, 100, 500]
  response:
    omega_h: [0.23, 0.9]
    order: 8
    history_periods: 40
    points_per_period: 128
