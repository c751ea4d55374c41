$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Section 'spur.verify': verification of the spur FE-LTCA mesh stiffness against independent
  analytical references (potential energy method with the Sainsot et al. fillet foundation,
  ISO 6336-1 c' and c_gamma_alpha, Kuang & Yang 1992), the single/double contact alternation and
  the mesh-convergence study (docs/verification_spur.md). The acceptance limits can only be
  tightened here, never loosened (their maxima are the limits of the study).
type: object
additionalProperties: false
properties:
  torque:
    type: [number, "null"]
    exclusiveMinimum: 0
    default: null
    description: >
      gear torque (N m) of the meshing artefact's load at which the curves are compared: one of
      the stored loads (to 1e-9 relative; T2 = w b d2/2 of a line load w of spur.ltca.loads,
      checked by the stage before any work); null = the largest stored load
  alternation_torque:
    type: [number, "null"]
    exclusiveMinimum: 0
    default: null
    description: >
      gear torque (N m) of the load whose load sharing is checked against the contact-ratio
      boundaries (one of the stored loads, as torque); null = the smallest stored load, the one nearest the
      rigid-body contact the contact ratio describes (the error at every load is stored too)
  min_load_share:
    type: number
    exclusiveMinimum: 0
    maximum: 0.2
    default: 0.01
    description: >
      a tooth pair counts as in contact where its share of the normal force exceeds this value
      (dimensionless)
  path_points:
    type: integer
    minimum: 11
    maximum: 2001
    default: 201
    description: number of points of the fine grid along the path of contact for the reference curves (1)
  n_figure_cycles:
    type: integer
    minimum: 1
    maximum: 4
    default: 2
    description: mesh cycles drawn in the stiffness figure (1)
  plane_strain:
    type: boolean
    default: false
    description: >
      potential energy method with E/(1 - nu^2) in bending and axial compression (wide-face
      limit) instead of the literature's plane-stress E (dimensionless switch)
  roll_offset:
    type: number
    minimum: -1.0
    maximum: 1.0
    default: 0.0
    description: >
      added to the meshing artefact's roll coordinate to obtain the absolute pinion angle of
      docs/conventions.md (tooth 0 symmetric about +y at zero); 0 for artefacts that follow the
      convention (rad)
  coupling:
    type: object
    additionalProperties: false
    default: {}
    description: >
      diagnostic coupled potential energy method (no acceptance limit): the neighbour-tooth cross
      compliance of each member from a whole-gear plane-elasticity FE (bore clamped, 9-node
      quadrilaterals; hypoidlab.reference.plane_fe) is added between the loaded pairs of the
      classical model (docs/verification_spur.md)
    properties:
      plane:
        enum: [stress, strain]
        default: stress
        description: >
          plane state of the coupled mesh stiffness (both are computed and stored; plane stress
          matches the literature's potential energy model) (dimensionless switch)
      refinement:
        type: number
        minimum: 0.5
        maximum: 4.0
        default: 1.0
        description: >
          factor on the element counts of the plane mesh (1 = 4 elements across a tooth, 10 along
          each tooth outline, 2 on the neck, 4 in the rim radially, 9-node quadrilaterals) (1)
      n_radii:
        type: integer
        minimum: 5
        maximum: 41
        default: 13
        description: >
          flank radii of the cross-compliance table per member, equally spaced from the start of
          the active profile to the tip (1)
      patch:
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.25
        description: >
          half arc length of the load and readout segment along the flank, in modules (the 3-D
          FE's patch_profile) (1)
      convergence:
        type: boolean
        default: false
        description: >
          also compute the mid-flank neighbour response on the 1.5x and 2x refined plane meshes
          and store its change (a few seconds) (dimensionless switch)
  limits:
    type: object
    additionalProperties: false
    default: {}
    description: acceptance limits of the verification (the study's values are the maxima/minima)
    properties:
      mesh_relative_difference:
        type: number
        exclusiveMinimum: 0
        maximum: 0.15
        default: 0.15
        description: >
          largest |mean FE mesh stiffness / reference - 1| against the potential energy method and
          against ISO 6336-1 c_gamma_alpha b (dimensionless)
      ky_correlation:
        type: number
        minimum: 0.95
        maximum: 1.0
        default: 0.95
        description: >
          smallest Pearson correlation of the FE single-pair stiffness with the Kuang & Yang pair
          stiffness along the path of contact (dimensionless)
      ky_mean_difference:
        type: number
        exclusiveMinimum: 0
        maximum: 0.20
        default: 0.20
        description: largest |mean FE single-pair stiffness / mean Kuang & Yang - 1| (dimensionless)
      alternation_error:
        type: number
        exclusiveMinimum: 0
        maximum: 0.02
        default: 0.02
        description: >
          largest distance between a single/double contact boundary of the FE load sharing and
          the one from the contact ratio, as a fraction of the mesh period (dimensionless)
      convergence:
        type: number
        exclusiveMinimum: 0
        maximum: 0.03
        default: 0.03
        description: >
          largest |mean TVMS of the refined FE mesh / mean TVMS of the base mesh - 1| (dimensionless)
