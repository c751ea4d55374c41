$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Top level of the study configuration. Each section has its own schema in this folder
  (spur_geometry, spur_fe, spur_ltca, spur_verify, hypoid_geometry, hypoid_fe, hypoid_ltca,
  fourier, dynamics); the
  Snakefile validates every one of them.
type: object
required: [spur, hypoid, fourier, dynamics]
additionalProperties: false
properties:
  results:
    type: string
    minLength: 1
    pattern: "[^/]"
    default: results
    description: folder of all outputs (relative to the working directory; not empty, not the root)
  spur:
    type: object
    required: [case, geometry, fe, ltca, verify]
    properties:
      case: {type: string, description: "spur gear case file (config/cases/)"}
  hypoid:
    type: object
    required: [case, geometry, fe, ltca]
    properties:
      case: {type: string, description: "hypoid gear case file (config/cases/)"}
  fourier: {type: object}
  dynamics: {type: object}
