$schema: "https://json-schema.org/draft/2020-12/schema"
title: spur gear pair case
description: >
  Gear data of an external spur gear pair cut by a basic rack with tip radius (ISO 53 / ISO 21771
  nomenclature). Units of the gear trade (mm, degrees, GPa); the stages convert to SI on reading.
type: object
additionalProperties: false
required: [module, pressure_angle, face_width, material, pinion, gear]
properties:
  name:
    type: string
    description: short name of the case
    default: spur
  description:
    type: string
    description: free text (source of the data)
    default: ""
  module:
    type: number
    exclusiveMinimum: 0
    maximum: 100
    description: normal module m (mm)
  pressure_angle:
    type: number
    minimum: 10
    maximum: 35
    description: pressure angle alpha of the basic rack (degrees)
  addendum_coefficient:
    type: number
    minimum: 0.5
    maximum: 1.5
    default: 1.0
    description: addendum coefficient h_a* of the gear (addendum h_a = h_a* m at x = 0) (1)
  clearance_coefficient:
    type: number
    minimum: 0
    maximum: 0.6
    default: 0.25
    description: >
      bottom clearance coefficient c* (1); the generating rack addendum is h_a0 = (h_a* + c*) m
  tip_radius_coefficient:
    type: number
    minimum: 0
    maximum: 0.6
    default: 0.38
    description: >
      tip radius of the generating rack cutter rho_a0* in multiples of the module (1); it must also
      leave a rack tip flat (checked: rho_a0 <= (pi m/4 - h_a0 tan alpha) cos alpha/(1 - sin alpha))
  face_width:
    type: number
    exclusiveMinimum: 0
    maximum: 2000
    description: face width b of both members (mm)
  min_tip_thickness_coefficient:
    type: number
    minimum: 0
    maximum: 1.0
    default: 0.2
    description: >
      smallest accepted arc tooth thickness on the tip circle, in multiples of the module (1);
      teeth with s_a below it are rejected as pointed
  material:
    type: object
    additionalProperties: false
    required: [youngs_modulus, poisson_ratio, density]
    description: material of both members (steel by default)
    properties:
      youngs_modulus:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        description: Young's modulus E (GPa)
      poisson_ratio:
        type: number
        minimum: 0
        exclusiveMaximum: 0.5
        description: Poisson ratio nu (1)
      density:
        type: number
        minimum: 500
        maximum: 25000
        description: mass density (kg/m3)
  pinion:
    $ref: "#/$defs/member"
    description: the driving member (1)
  gear:
    $ref: "#/$defs/member"
    description: the driven member (2)
$defs:
  member:
    type: object
    additionalProperties: false
    required: [teeth, bore_radius]
    properties:
      teeth:
        type: integer
        minimum: 5
        maximum: 400
        description: number of teeth z (1)
      profile_shift:
        type: number
        minimum: -1.5
        maximum: 1.5
        default: 0.0
        description: profile-shift coefficient x (1), positive away from the gear centre
      bore_radius:
        type: number
        exclusiveMinimum: 0
        maximum: 5000
        description: >
          radius of the shaft bore (mm), where the FE body is clamped (> 0: a disc without a
          bore would have no support); the body between bore and root circle is a solid disc
          (the rim thickness r_f - bore_radius must be at least one module)
