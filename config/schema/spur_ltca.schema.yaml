$schema: "https://json-schema.org/draft/2020-12/schema"
title: spur LTCA stage parameters (config section spur.ltca)
description: >
  Loaded tooth contact analysis of the spur verification pair over the roll (docs/ltca.md):
  loads, roll sampling, tooth pairs tracked and the sizing of the contact problem. Geometry and
  compliance come from the spur geometry and compliance artefacts.
type: object
additionalProperties: false
properties:
  loads:
    type: array
    minItems: 1
    maxItems: 20
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0, maximum: 5000}
    default: [100, 200, 300]
    description: >
      nominal line loads w = F_t / b (N per mm face width), F_t the tangential force at the
      reference circle of the gear (ISO 6336-1); the gear torque is T2 = w b d2 / 2. Sorted
      ascending by the stage; with two or more loads the tangent stiffness is taken across them
  n_roll:
    type: integer
    minimum: 8
    maximum: 2000
    default: 32
    description: roll positions per mesh cycle 2π/z1, uniformly spaced, end point excluded (1)
  cycles:
    type: integer
    minimum: 1
    maximum: 4
    default: 2
    description: >
      mesh cycles computed (1); the first is the meshing artefact, all are kept as *_all
      variables and their agreement is reported as the periodicity error
  n_pairs:
    type: integer
    minimum: 1
    maximum: 7
    default: 3
    description: tooth pairs tracked at every position (1), centred on the pair nearest the pitch point
  separation_cutoff:
    type: number
    minimum: 1.0e-7
    maximum: 1.0e-3
    default: 2.0e-5
    description: >
      pinion nodes whose unloaded gap exceeds this (m) are left out of the contact problem; every
      left-out node that could close is checked after the solve and added if it would penetrate,
      so the value sizes the problem but does not change the answer
  cell_samples:
    type: array
    minItems: 2
    maxItems: 2
    items: {type: integer, minimum: 1, maximum: 15}
    default: [7, 3]
    description: >
      samples of the unloaded gap per cell along the profile and across the face (1), from which
      the cell gap is taken (cell_gap). One across the face suffices for spur gears, whose
      contact lines are parallel to the axis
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
  single_pair_stiffness:
    type: boolean
    default: true
    description: also solve each pair alone at the same torque to get the single-pair stiffness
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
  reference_pinion_speed:
    type: number
    exclusiveMinimum: 0
    maximum: 100000
    default: 104.71975511965977
    description: pinion speed (rad/s) at which the artefact states the mesh frequency (default 1000 rpm)
