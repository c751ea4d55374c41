$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Section 'fourier': truncated Fourier fits of the mesh stiffness (tvms) and the loaded and
  unloaded transmission errors (lte, ute) of a meshing artefact over one mesh cycle, and the selection of the
  series order (docs/fourier.md).
type: object
additionalProperties: false
properties:
  meshing:
    type: string
    enum: [spur, hypoid]
    default: hypoid
    description: >
      which meshing artefact is fitted: results/<meshing>/meshing.nc ("spur" = the
      verification pair, "hypoid" = the studied hypoid pair)
  max_order:
    type: integer
    minimum: 1
    maximum: 32
    default: 12
    description: >
      largest series order n fitted (orders 1..max_order are all fitted and stored);
      needs 2*max_order+1 <= number of roll positions of the meshing artefact (dimensionless)
  selection:
    type: object
    additionalProperties: false
    default: {}
    description: how the order used as "selected" is chosen per load and quantity
    properties:
      rule:
        type: string
        enum: [r2_threshold, adjusted_r2_max]
        default: r2_threshold
        description: >
          r2_threshold = smallest order with R² >= r2_threshold (if none: chosen by fallback,
          flagged); adjusted_r2_max = order of the largest adjusted R² (dimensionless)
      fallback:
        type: string
        enum: [adjusted_r2_max, max_order]
        default: adjusted_r2_max
        description: >
          order taken by rule r2_threshold when no order reaches r2_threshold (flagged):
          adjusted_r2_max = order of the largest adjusted R² (the smallest residual variance
          SS_res/(N - p)); max_order = the largest fitted order, which also fits the noise
          (dimensionless)
      r2_threshold:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.999
        description: coefficient of determination an order must reach (dimensionless, inclusive)
  kept_orders:
    type: array
    items: {type: integer, minimum: 1, maximum: 32}
    uniqueItems: true
    default: [2, 8]
    description: >
      orders shown next to the selected one in figures and tables (the paper compares 2 and 8);
      each must be <= max_order (dimensionless)
  plot_loads:
    type: array
    items: {type: number, exclusiveMinimum: 0}
    default: []
    description: >
      loads (gear torque, N m) drawn in the figures, each one of the loads of the meshing
      artefact ('<fourier.meshing>: ltca: loads', checked before any job); empty = every load
