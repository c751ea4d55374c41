$schema: "https://json-schema.org/draft/2020-12/schema"
title: hypoid loaded tooth contact analysis
description: parameters of the stage hypoid-ltca (config key hypoid.ltca)
type: object
additionalProperties: false
properties:
  loads:
    type: array
    minItems: 1
    maxItems: 64
    items: {type: number, exclusiveMinimum: 0, maximum: 100000}
    uniqueItems: true
    default: [30, 100, 250, 500, 750, 1000, 1500, 2000, 3000, 4000, 5000, 6000]
    description: gear (output) torques of the load cases (N m); the smallest is the light-load pattern
  n_roll:
    type: integer
    minimum: 8
    maximum: 720
    default: 60
    description: roll positions per mesh cycle 2 pi / z1, uniformly spaced, end point excluded (1)
  n_pairs:
    type: integer
    enum: [3, 5, 7, 9]
    default: 5
    description: tooth pairs tracked at every position, odd (a window symmetric about the central pair); the stage stops if an untracked pair could touch (1)
  side:
    type: string
    enum: [drive, coast]
    default: drive
    description: flank pair in contact (drive = pinion driving forward)
  separation_cutoff:
    type: number
    exclusiveMinimum: 0
    maximum: 0.001
    default: 0.00003
    description: cells with a larger unloaded separation start outside the contact problem; they are re-admitted when they would penetrate, so it only sizes the problem (m)
  contact_refinement:
    oneOf:
      - {type: integer, minimum: 1, maximum: 4}
      - {type: array, items: {type: integer, minimum: 1, maximum: 4}, minItems: 2, maxItems: 2}
    default: 1
    description: contact cells per pinion grid cell and direction, or [across the profile (u), along the face (v)]; the cells are resampled from the flank spline, the bulk FE compliance (on the grid nodes) is interpolated at them, the half-space part is computed on them, so the contact patch resolution is decoupled from the FE load points (1)
  cell_gap:
    type: string
    enum: [mean, closest]
    default: mean
    description: >
      what a contact cell takes as its unloaded gap: "mean", the mean over the samples of its box
      that can touch (the weak form of the contact condition for the cell's uniform pressure; on
      the hypoid study's cells the mean TVMS lies within 0.2-2.3 % of cells twice as fine), or
      "closest", its closest point (the cell closes when any part of it touches, so coarse cells
      make the contact too stiff: +5 to +30 % on the same cells, but fewer positions beyond 2 %
      in the per-position CED cross-check); either way the contact point is the closest point and
      each pair's rigid contact, and so the unloaded TE, the exact one (docs/ltca.md, "Cell gap")
  contact_cell_shear:
    oneOf:
      - {type: string, enum: [auto]}
      - {type: number, minimum: -1000, maximum: 1000}
    default: 0
    description: >
      du/dv of the contact cells' long sides in the pinion's (u, v) parameters (u fraction of the
      depth, v face position in m; 1/m): 0 keeps the tributary boxes of the grid; "auto" shears
      them along the instantaneous contact line measured from the rigid TCA, so that their narrow
      side lies across the line — on the study pair the mean TVMS of 81 x 61 cells drops 2.4-8 %
      toward the zero-cell limit at the same cost, but the per-position CED cross-check at light
      load gets worse (docs/ltca_hypoid.md, "Cells along the contact line")
  contact_near:
    type: number
    minimum: 1.5
    maximum: 10
    default: 3
    description: >
      half-space (Boussinesq) entries between cells whose centres are closer than this many
      times the larger side of the two cells (physical distance, skewed grids included) are
      averaged exactly over the receiving cell (closed form); farther entries use the
      cell-centre value, within about (side/distance)²/12 of the average (< 1 % at 3; below
      1.5 touching diagonal neighbours would take the centre value) (1)
  single_pair:
    type: boolean
    default: false
    description: also solve each pair alone for the single-pair stiffness (doubles the run time)
  kkt_tolerance:
    type: number
    exclusiveMinimum: 0
    maximum: 0.001
    default: 1.0e-8
    description: largest relative complementarity residual accepted at any position and load (1)
  edge_share_threshold:
    type: number
    minimum: 0
    maximum: 1
    default: 0.001
    description: a load case counts as edge contact when a flank edge carries more than this share of the emf at some position (1)
