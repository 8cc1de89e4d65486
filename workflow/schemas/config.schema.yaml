$schema: "https://json-schema.org/draft/2020-12/schema"
description: stickslip pipeline configuration (all parameters dimensionless)
type: object
additionalProperties: false
required: [scenes]
properties:
  results: {type: string, default: results, description: output root directory}
  chunk_size: {type: integer, minimum: 1, maximum: 1000000, default: 250,
               description: parameter points per chunk job}
  threads: {type: integer, minimum: 1, maximum: 1024, default: 2,
            description: numba threads per compute job}
  numba_cache_dir: {type: string, default: .numba_cache}
  dask:
    type: object
    additionalProperties: false
    default: {scheduler: threads, workers: 2}
    properties:
      scheduler: {type: string, default: threads,
                  description: '"threads", "synchronous", "local_cluster" or a scheduler address'}
      workers: {type: integer, minimum: 1, maximum: 1024, default: 2}
  scenes:
    type: object
    additionalProperties: false
    minProperties: 1
    properties:
      fig05: {$ref: "#/$defs/stick_map"}
      fig06: {$ref: "#/$defs/reference_maps"}
      fig07: {$ref: "#/$defs/bifurcation"}
      fig08: {$ref: "#/$defs/bifurcation"}
      fig09: {$ref: "#/$defs/bifurcation"}
      fig10: {$ref: "#/$defs/bifurcation"}
      fig11: {$ref: "#/$defs/history"}
      fig12: {$ref: "#/$defs/history"}
      fig13: {$ref: "#/$defs/history"}
      fig14: {$ref: "#/$defs/history"}
      fig15: {$ref: "#/$defs/history"}
      fig16: {$ref: "#/$defs/history"}
      map_comparison: {$ref: "#/$defs/map_comparison"}
      trade_study: {$ref: "#/$defs/trade_study"}
$defs:
  a: {type: number, minimum: 0, description: "a = A/x_s, >= 0"}
  a_pos: {type: number, exclusiveMinimum: 0, description: "a > 0 (log axis)"}
  Omega: {type: number, exclusiveMinimum: 0, description: "Omega = omega_b/omega, > 0"}
  eta: {type: number, minimum: 0, maximum: 1, description: "eta = F_k/F_s in [0, 1]"}
  pair:
    type: array
    minItems: 2
    maxItems: 2
    items: {type: number}
  periods: {type: integer, minimum: 0, maximum: 10000000}
  stick_map:
    type: object
    additionalProperties: false
    required: [kind]
    properties:
      kind: {const: stick_map}
      alpha: {$ref: "#/$defs/pair", default: [-3.0, 3.0]}
      lam: {$ref: "#/$defs/pair", default: [-1.5, 1.5]}
      n_alpha: {type: integer, minimum: 2, maximum: 100000, default: 601}
      n_lam: {type: integer, minimum: 2, maximum: 100000, default: 301}
  reference_maps:
    type: object
    additionalProperties: false
    required: [kind, a, Omega, eta]
    properties:
      kind: {const: reference_maps}
      a: {type: array, minItems: 2, maxItems: 2, items: {$ref: "#/$defs/a_pos"}}
      Omega: {type: array, minItems: 2, maxItems: 2, items: {$ref: "#/$defs/Omega"}}
      n_a: {type: integer, minimum: 2, maximum: 100000, default: 300}
      n_Omega: {type: integer, minimum: 2, maximum: 100000, default: 400}
      eta: {type: array, minItems: 1, items: {$ref: "#/$defs/eta"}}
  bifurcation:
    type: object
    additionalProperties: false
    required: [kind, swept, range, n, eta]
    properties:
      kind: {const: bifurcation}
      swept: {enum: [a, Omega]}
      range: {$ref: "#/$defs/pair"}
      n: {type: integer, minimum: 1, maximum: 10000000}
      a: {$ref: "#/$defs/a"}
      Omega: {$ref: "#/$defs/Omega"}
      eta: {$ref: "#/$defs/eta"}
      n_transient: {$ref: "#/$defs/periods", default: 500}
      n_record: {type: integer, minimum: 1, maximum: 1000000, default: 100}
  history:
    type: object
    additionalProperties: false
    required: [kind, a, Omega, eta]
    properties:
      kind: {enum: [time_history, phase_portrait]}
      a: {$ref: "#/$defs/a"}
      Omega: {$ref: "#/$defs/Omega"}
      eta: {$ref: "#/$defs/eta"}
      t_end: {type: number, exclusiveMinimum: 0, default: 1000.0}
      dt: {type: number, exclusiveMinimum: 0, default: 0.02}
      last: {type: number, exclusiveMinimum: 0, default: 60.0}
  map_comparison:
    type: object
    additionalProperties: false
    required: [kind, a, Omega, eta]
    properties:
      kind: {const: map_comparison}
      a: {type: array, minItems: 2, maxItems: 2, items: {$ref: "#/$defs/a_pos"}}
      Omega: {type: array, minItems: 2, maxItems: 2, items: {$ref: "#/$defs/Omega"}}
      n_a: {type: integer, minimum: 2, maximum: 100000, default: 160}
      n_Omega: {type: integer, minimum: 2, maximum: 100000, default: 160}
      eta: {type: array, minItems: 1, items: {$ref: "#/$defs/eta"}}
      n_transient: {$ref: "#/$defs/periods", default: 500}
      n_record: {type: integer, minimum: 16, maximum: 1000000, default: 100}
      max_periods: {$ref: "#/$defs/periods", default: 10000}
      max_events: {type: integer, minimum: 1, maximum: 1000000000000, default: 5000000}
      locus_eta: {type: array, items: {$ref: "#/$defs/eta"}, default: []}
      locus_n_a: {type: integer, minimum: 2, maximum: 100000, default: 120}
      locus_n_Omega: {type: integer, minimum: 1, maximum: 100000, default: 60}
      locus_Omega: {type: array, minItems: 2, maxItems: 2, items: {$ref: "#/$defs/Omega"},
                    default: [0.1, 1.0]}
  trade_study:
    type: object
    additionalProperties: false
    required: [kind]
    properties:
      kind: {const: trade_study}
      repeats: {type: integer, minimum: 1, maximum: 100, default: 3}
      horizon_periods: {type: integer, minimum: 1, maximum: 100000, default: 20}
      quick: {type: boolean, default: false}
