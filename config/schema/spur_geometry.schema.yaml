$schema: "https://json-schema.org/draft/2020-12/schema"
title: spur geometry stage parameters (config section spur.geometry)
description: >
  Sampling of the spur tooth outlines (for the FE compliance mesh) and of the drive-flank grids
  (for the LTCA). Gear data come from the case file (config key spur.case).
type: object
additionalProperties: false
properties:
  n_root:
    type: integer
    minimum: 2
    maximum: 201
    default: 6
    description: points of each outline on the root circle, space centre to fillet start (1)
  n_fillet:
    type: integer
    minimum: 3
    maximum: 1001
    default: 24
    description: points of each outline on the trochoidal root fillet, ends included (1)
  n_involute:
    type: integer
    minimum: 3
    maximum: 1001
    default: 32
    description: points of each outline on the involute, form radius to tip, ends included (1)
  n_profile:
    type: integer
    minimum: 3
    maximum: 2001
    default: 41
    description: nodes of each drive-flank grid along the profile (uniform in roll angle) (1)
  n_face:
    type: integer
    minimum: 2
    maximum: 501
    default: 11
    description: nodes of each drive-flank grid across the face width (uniform in z) (1)
  sap_margin:
    type: number
    minimum: 0
    maximum: 0.5
    default: 0.1
    description: >
      the flank grid starts this far before the start of active profile, measured along the line
      of action in multiples of the base pitch (1), so early (edge) contact under load is caught;
      it is clipped at the form radius r_Ff
  inertia_points:
    type: integer
    minimum: 20
    maximum: 5000
    default: 400
    description: points per outline segment used to integrate member mass and polar inertia (1)
