$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Section 'hypoid: verify:': FE mesh-convergence and reciprocity check of the hypoid member
  compliances (docs/compliance_hypoid.md). The compliance of both members is recomputed with every
  element count of 'hypoid: fe: mesh' times 'refinement', the LTCA is run at the single gear torque
  'load' (one of 'hypoid: ltca: loads') on the refined compliances, and the stage hypoid-verify compares the mean
  TVMS and reports the Maxwell–Betti reciprocity of every influence matrix. The acceptance limits
  can only be tightened here, never loosened (their maxima are the limits of the study).
type: object
additionalProperties: false
properties:
  enabled:
    type: boolean
    default: true
    description: >
      run the check in the study DAG (false in the coarse CI configuration: the refined pinion
      ring alone is about four times the base DOF)
  refinement:
    type: number
    minimum: 1.25
    maximum: 3
    default: 1.5
    description: >
      factor on every element count of 'hypoid: fe: mesh' (times its own refinement, each count
      rounded up) for the refined level (dimensionless)
  load:
    type: number
    exclusiveMinimum: 0
    maximum: 100000
    default: 2000
    description: gear (output) torque of the single LTCA load case compared between the levels (N m)
  tvms_tolerance:
    type: number
    exclusiveMinimum: 0
    maximum: 0.03
    default: 0.03
    description: >
      accepted |relative change| of the mean TVMS at 'load' from the base to the refined mesh
      (dimensionless)
  reciprocity_tolerance:
    type: number
    exclusiveMinimum: 0
    maximum: 0.01
    default: 0.01
    description: >
      accepted relative asymmetry max|C0 - C0^T|/max|C0| of each member's FE centre block, and
      of max|C[+o] - C[-o]^T|/max|C[+o]| for a closed-ring member (dimensionless)
