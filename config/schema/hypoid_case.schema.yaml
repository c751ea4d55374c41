$schema: "https://json-schema.org/draft/2020-12/schema"
title: hypoid / spiral bevel gear pair case (ISO 23509:2016 initial data)
description: >
  Design data of a face-milled spiral bevel (Method 0, zero offset) or hypoid (Method 1, Gleason)
  gear pair in the nomenclature of ISO 23509:2016 (keys are the standard's symbols in ASCII).
  Units of the gear trade: mm, degrees, GPa, r/min; the stages convert to SI on reading.
  Member 1 is the pinion, member 2 the wheel (gear). The blank stage takes both methods; the
  machine settings and every stage after them need a hypoid (Method 1, a > 0).
type: object
additionalProperties: false
required: [method, z1, z2, b2, rc0, alpha_dD, alpha_dC]
if:
  properties: {data_type: {const: I}}
  required: [data_type]
then:
  required: [k_hap, k_hfp, x_hm1, x_smn]
else:
  required: [c_ham, k_d, k_c, k_t]
properties:
  name:
    type: string
    default: hypoid
    description: short name of the case
  description:
    type: string
    default: ""
    description: free text (source of the data)
  method:
    type: integer
    enum: [0, 1]
    description: >
      ISO 23509 pitch-cone method: 0 = bevel gear without offset (a = 0, beta_m2 given),
      1 = hypoid, Gleason face milling (a > 0, desired pinion spiral angle beta_m1 given) (1)
  process:
    type: string
    enum: [face_milling]
    default: face_milling
    description: cutting process; only face milling (single indexing, circular lengthwise tooth) is supported
  Sigma:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 180
    default: 90.0
    description: shaft angle Sigma (degrees)
  a:
    type: number
    minimum: 0
    maximum: 1000
    default: 0.0
    description: hypoid offset a (mm); 0 for Method 0, > 0 for Method 1
  z1:
    type: integer
    minimum: 5
    maximum: 200
    description: number of pinion teeth z1 (1)
  z2:
    type: integer
    minimum: 5
    maximum: 400
    description: number of wheel teeth z2 (1), z2 >= z1
  de2:
    type: number
    exclusiveMinimum: 0
    maximum: 5000
    description: outer pitch diameter of the wheel de2 (mm); give exactly one of de2 and dm2
  dm2:
    type: number
    exclusiveMinimum: 0
    maximum: 5000
    description: >
      mean pitch diameter of the wheel dm2 (mm); alternative to de2, the calculation point is then
      the middle of the face width (c_be2 = 0.5)
  b2:
    type: number
    exclusiveMinimum: 0
    maximum: 1000
    description: wheel face width b2 along the pitch cone (mm)
  beta_m1:
    type: number
    minimum: 0
    maximum: 60
    description: desired mean spiral angle of the pinion beta_Delta1 (degrees); required by Method 1
  beta_m2:
    type: number
    minimum: 0
    maximum: 60
    description: mean spiral angle of the wheel beta_m2 (degrees); required by Method 0 (beta_m1 = beta_m2)
  rc0:
    type: number
    exclusiveMinimum: 0
    maximum: 2000
    description: nominal cutter radius rc0 (mm), radius of the face-mill cutter at the calculation point
  hand1:
    type: string
    enum: [left, right]
    default: left
    description: hand of spiral of the pinion (the wheel has the opposite hand)
  alpha_dD:
    type: number
    minimum: 5
    maximum: 35
    description: design pressure angle of the drive flank alpha_dD (degrees)
  alpha_dC:
    type: number
    minimum: 5
    maximum: 35
    description: design pressure angle of the coast flank alpha_dC (degrees)
  f_alim:
    type: number
    minimum: 0
    maximum: 1
    default: 1.0
    description: >
      influence factor of the limit pressure angle f_alim (1): alpha_nD = alpha_dD + f_alim alpha_lim,
      alpha_nC = alpha_dC - f_alim alpha_lim (1 = balanced effective pressure angles)
  data_type:
    type: string
    enum: [I, II]
    default: II
    description: >
      form of the tooth depth and thickness data (ISO 23509 Table 3): II = Gleason factors c_ham,
      k_d, k_c, k_t; I = basic crown gear factors k_hap, k_hfp, x_hm1, x_smn
  k_hap:
    type: number
    minimum: 0.5
    maximum: 1.5
    description: basic crown gear addendum factor k_hap (1), hmw = 2 k_hap m_mn (data type I)
  k_hfp:
    type: number
    minimum: 0.5
    maximum: 2.0
    description: basic crown gear dedendum factor k_hfp (1) (data type I)
  x_hm1:
    type: number
    minimum: -1
    maximum: 1
    description: profile shift coefficient of the pinion x_hm1 (1) (data type I)
  x_smn:
    type: number
    minimum: -0.5
    maximum: 0.5
    description: theoretical mean normal thickness modification coefficient x_smn (1) (data type I)
  c_ham:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    description: mean addendum factor of the wheel c_ham (1), ham2 = c_ham hmw (data type II)
  k_d:
    type: number
    minimum: 1.0
    maximum: 3.0
    description: depth factor k_d (1), mean working depth hmw = k_d m_mn (data type II)
  k_c:
    type: number
    exclusiveMinimum: 0
    maximum: 0.4
    description: clearance factor k_c (1), clearance c = k_c hmw (data type II)
  k_t:
    type: number
    minimum: -0.5
    maximum: 0.5
    description: >
      thickness factor k_t (1): theoretical mean normal thickness modification x_smn = k_t/2
      (pinion thicker for k_t > 0) (data type II)
  backlash:
    type: object
    additionalProperties: false
    default: {kind: outer_transverse, value: 0.0}
    description: design backlash, shared equally by both members (ISO 23509 formulae 202-210)
    properties:
      kind:
        type: string
        enum: [outer_transverse, outer_normal, mean_transverse, mean_normal, none]
        default: outer_transverse
        description: >
          which backlash is given: outer transverse j_et2, outer normal j_en, mean transverse j_mt2,
          mean normal j_mn, or none (theoretical thickness)
      value:
        type: number
        minimum: 0
        maximum: 5
        default: 0.0
        description: the backlash (mm)
  taper:
    type: object
    additionalProperties: false
    default: {kind: standard}
    description: >
      depthwise tooth taper of the wheel, which fixes the addendum and dedendum angles theta_a2,
      theta_f2 (ISO 23509 Annex C.5) or gives them directly (kind manual)
    properties:
      kind:
        type: string
        enum: [manual, standard, uniform, constant_slot_width, modified_slot_width]
        default: standard
        description: >
          standard depth (root apex at the pitch apex), uniform depth, constant slot width (duplex),
          modified slot width (smaller of duplex and 1.3 x standard), or manual theta_a2/theta_f2
      theta_a2:
        type: number
        minimum: -10
        maximum: 15
        description: wheel addendum angle theta_a2 (degrees), kind manual only
      theta_f2:
        type: number
        minimum: -10
        maximum: 15
        description: wheel dedendum angle theta_f2 (degrees), kind manual only
  limits:
    type: object
    additionalProperties: false
    default: {}
    description: design limits checked before the calculation (bad input stops with an error)
    properties:
      max_face_width_ratio:
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.35
        description: largest accepted b2/Re2 (1); Gleason and ISO 23509 recommend b2 <= 0.3 Re2
      max_face_width_modules:
        type: number
        exclusiveMinimum: 0
        maximum: 20
        default: 12
        description: largest accepted b2/met2 (1); the guideline is b2 <= 10 met2
      max_offset_ratio:
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.25
        description: largest accepted a/de2 (1); hypoid offsets above 25 % of de2 are not designed this way
      undercut:
        type: string
        enum: [error, ignore]
        default: error
        description: what an undercut found by ISO 23509 clause 8 does (error stops the run)
  material:
    type: object
    additionalProperties: false
    default: {}
    description: material of both members
    properties:
      youngs_modulus:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 206.0
        description: Young's modulus E (GPa)
      poisson_ratio:
        type: number
        minimum: 0
        exclusiveMaximum: 0.5
        default: 0.3
        description: Poisson ratio nu (1)
      density:
        type: number
        minimum: 500
        maximum: 25000
        default: 7850.0
        description: mass density rho (kg/m3)
  operation:
    type: object
    additionalProperties: false
    default: {}
    description: reference operating point
    properties:
      pinion_speed:
        type: number
        exclusiveMinimum: 0
        maximum: 100000
        default: 1000.0
        description: pinion speed n1 (r/min); the mesh frequency is z1 n1 / 60 (Hz)
      pinion_torque:
        type: number
        minimum: 0
        maximum: 1000000
        default: 0.0
        description: reference pinion torque T1 (N m), informative
  pinion_body:
    type: object
    additionalProperties: false
    default: {}
    description: >
      the pinion's integral shaft behind the heel (two bearing seats) and the spigot in front of
      the toe (pilot bearing of a straddle mounting), axisymmetric (mm)
    properties:
      bore_diameter:
        type: number
        minimum: 0
        maximum: 2000
        default: 0.0
        description: central through bore (mm), 0 for a solid pinion
      inner_seat_diameter:
        type: number
        exclusiveMinimum: 0
        maximum: 2000
        description: diameter of the bearing seat next to the pinion head (mm); default 0.8 x root diameter at the heel
      inner_seat_length:
        type: number
        minimum: 0
        maximum: 5000
        description: length of that seat, from the back cone (mm); default 1.0 x its diameter
      outer_seat_diameter:
        type: number
        exclusiveMinimum: 0
        maximum: 2000
        description: diameter of the outer bearing seat and spline end (mm); default 0.8 x inner seat
      outer_seat_length:
        type: number
        minimum: 0
        maximum: 5000
        description: length of the outer seat and spline end (mm); default 1.5 x its diameter
      nose_diameter:
        type: number
        minimum: 0
        maximum: 2000
        default: 0.0
        description: diameter of the pilot-bearing spigot in front of the toe (mm), 0 for none
      nose_length:
        type: number
        minimum: 0
        maximum: 5000
        default: 0.0
        description: length of the spigot (mm)
  gear_body:
    type: object
    additionalProperties: false
    default: {}
    description: >
      the ring gear body below the root cone: bore, flat front face at the toe root, back cone
      from the heel root down to the flat mounting face, and the bolt holes in it (mm)
    properties:
      bore_diameter:
        type: number
        exclusiveMinimum: 0
        maximum: 5000
        description: pilot bore on the differential case (mm); default 0.75 x root diameter at the toe
      mounting_face_distance:
        type: number
        minimum: 0
        maximum: 1000
        description: >
          axial distance of the mounting face behind the heel root point (mm); default 0.1 x de2
      bolt_circle_diameter:
        type: number
        minimum: 0
        maximum: 5000
        default: 0.0
        description: bolt circle diameter of the mounting holes (mm), 0 for no holes
      bolt_count:
        type: integer
        minimum: 0
        maximum: 100
        default: 0
        description: number of mounting holes (1)
      bolt_hole_diameter:
        type: number
        minimum: 0
        maximum: 200
        default: 0.0
        description: diameter of the mounting holes (mm)
      bolt_hole_depth:
        type: number
        minimum: 0
        maximum: 1000
        default: 0.0
        description: depth of the mounting holes from the mounting face (mm)
  machine_settings:
    type: object
    description: face-milling machine settings; validated by the machine-settings stage
  design_targets:
    type: object
    additionalProperties: false
    description: >
      contact pattern and transmission error aimed at by the machine settings; each given key
      takes precedence over machine_settings.pinion.targets (docs/hypoid_geometry.md)
    properties:
      mean_contact_point:
        type: object
        additionalProperties: false
        description: >
          mean contact point M on the gear flank (without it M is the calculation point P)
        properties:
          face:
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: 0.5
            description: fraction of the face width from the toe (0) to the heel (1) along the pitch generatrix (1)
          profile:
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: 0.5
            description: >
              fraction of the working depth at that face position, from the lowest line the pinion
              tip reaches (0) to the gear tip (1) (1)
      path_angle:
        description: >
          contact-path angle on the gear's projected tooth plane from the pitch generatrix (toward
          the heel) to the path (toward the tip) (deg), one value for both flanks or one per flank
        oneOf:
          - {type: number, minimum: 5, maximum: 175}
          - type: object
            additionalProperties: false
            minProperties: 1
            properties:
              drive: {type: number, minimum: 5, maximum: 175}
              coast: {type: number, minimum: 5, maximum: 175}
      ellipse_length_fraction:
        description: >
          major axis of the contact ellipse at 6.32 um approach over the gear face width b2 (1):
          a value, or a [low, high] range whose middle is used
        oneOf:
          - {type: number, exclusiveMinimum: 0, maximum: 1}
          - type: array
            minItems: 2
            maxItems: 2
            items: {type: number, exclusiveMinimum: 0, maximum: 1}
      te_amplitude:
        type: number
        exclusiveMinimum: 0
        maximum: 500
        description: amplitude of the parabolic unloaded transmission error at the transfer points (arcsec)
