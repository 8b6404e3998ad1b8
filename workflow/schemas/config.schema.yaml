$schema: "https://json-schema.org/draft/2020-12/schema"
title: configuration of the immersed-avalanches workflow
description: >
  Validated by the Snakefile (snakemake.utils.validate, which also fills the defaults
  below). Every value that fails carries an `x-message` that the workflow prints
  together with the config path (immersed/wfutil.py: validate_config).
type: object
additionalProperties: false
x-message: "unknown top-level key (allowed: the properties of workflow/schemas/config.schema.yaml)"
required: [profile, backends, grid]
properties:
  profile:
    type: string
    enum: [smoke, quick, paper]
    x-message: "profile must be one of smoke, quick, paper (the preparation profiles immersed/profiles/prepare/ and the results folder results/<profile>/)"
  inputs:
    type: string
    enum: [raw, records]
    default: raw
    x-message: "inputs must be raw (the runs' raw outputs) or records (reduced records, postproc.records: nothing is simulated)"
  run_profile:
    type: string
    enum: [smoke, quick, paper, campaign]
    x-message: "run_profile must be one of smoke, quick, paper, campaign (the run profiles immersed/profiles/run/)"
    description: run profile of the runs and dry tilting tests (default the value of profile)
  backends:
    type: array
    minItems: 1
    uniqueItems: true
    x-message: "backends must be a non-empty list of distinct names from [yade, liggghts, openfoam]"
    items:
      type: string
      enum: [yade, liggghts, openfoam]
      x-message: "backend must be one of yade, liggghts, openfoam"
  reference_backend:
    type: string
    enum: [yade, liggghts, openfoam]
    x-message: "reference_backend must be one of the listed backends (yade, liggghts, openfoam)"
    description: backend whose runs make the paper figures (default the first of backends)
  grid:
    type: array
    minItems: 1
    x-message: "grid must be a non-empty list of {theta: <deg>, nu0: [<packing fractions>]}"
    items:
      type: object
      additionalProperties: false
      required: [theta, nu0]
      x-message: "each grid entry needs exactly the keys theta and nu0"
      properties:
        theta:
          type: number
          exclusiveMinimum: 0
          exclusiveMaximum: 45
          x-message: "slope angle theta (degrees) must be in (0, 45)"
        nu0:
          type: array
          minItems: 1
          uniqueItems: true
          x-message: "nu0 must be a non-empty list of distinct packing fractions"
          items:
            type: number
            minimum: 0.5
            maximum: 0.7
            x-message: "packing fraction nu0 must be in [0.5, 0.7] (at most 3 decimals)"
  backend_grids:
    type: object
    propertyNames:
      enum: [yade, liggghts, openfoam]
    x-message: "backend_grids maps a backend of backends (yade, liggghts, openfoam) to its part of the grid, a list of {theta: <deg>, nu0: [<packing fractions>]}"
    additionalProperties:
      $ref: "#/properties/grid"
    description: >
      The runs of a backend that does not run the whole grid (e.g. a cross-check backend on
      two beds), each point one of the grid's; a backend not listed runs the whole grid, the
      reference backend always does. Figures S1/S2 compare the backends on these points.
  theta_main:
    type: number
    default: 26
    exclusiveMinimum: 0
    exclusiveMaximum: 45
    x-message: "theta_main (degrees, the angle of the nu0 series, figs 4-6, 9, 13, 15, 16, 18, 19) must be in (0, 45) and in the grid"
  seed:
    type: integer
    minimum: 0
    default: 1
    x-message: "seed (bed preparation) must be an integer >= 0"
  figures:
    description: figures to make ("all", or a list of 2..21 / "S1" backend comparison, "S2" OpenFOAM cross-check, "S3" LBM validation sheet)
    default: all
    x-message: "figures must be \"all\" or a list of figure numbers 2..21 or S1, S2, S3"
    oneOf:
      - type: string
        enum: [all]
      - type: array
        minItems: 1
        uniqueItems: true
        items:
          oneOf:
            - type: integer
              minimum: 2
              maximum: 21
            - type: string
              pattern: "^(0?[2-9]|1[0-9]|2[01]|S[123])$"
  figure_errors:
    type: string
    enum: [placeholder, fail]
    default: placeholder
    x-message: "figure_errors must be placeholder (a figure that cannot be made from the data becomes a labelled placeholder) or fail"
  fig04:
    type: object
    additionalProperties: false
    default: {loose: 0.57, dense: 0.63}
    x-message: "fig04 takes loose and dense packing fractions in [0.5, 0.7]"
    properties:
      loose: {type: number, minimum: 0.5, maximum: 0.7, default: 0.57, x-message: "fig04.loose must be in [0.5, 0.7]"}
      dense: {type: number, minimum: 0.5, maximum: 0.7, default: 0.63, x-message: "fig04.dense must be in [0.5, 0.7]"}
  dense_nu0:
    type: number
    minimum: 0.5
    maximum: 0.7
    default: 0.63
    x-message: "dense_nu0 (the bed of figs 3, 7, 10, 11, 12, 20; nearest in the grid) must be in [0.5, 0.7]"
  repose:
    type: object
    additionalProperties: false
    default: {enabled: false}
    x-message: "repose takes enabled (bool) and nu0 (list of packing fractions of the beds tilted dry)"
    properties:
      enabled:
        type: boolean
        default: false
        x-message: "repose.enabled must be true or false"
      nu0:
        type: array
        minItems: 1
        items: {type: number, minimum: 0.5, maximum: 0.7, x-message: "repose.nu0 values must be in [0.5, 0.7] and in the grid"}
  scaling:
    type: array
    default: []
    x-message: "scaling is a list of {nu0, theta, runs}: runs of one grid bed and angle at other viscosities, compared with the reference backend's run of it (postproc.scaling)"
    items:
      type: object
      additionalProperties: false
      required: [nu0, theta, runs]
      x-message: "a scaling entry has nu0 and theta (a point of the grid) and runs (folders of that bed and angle at other viscosities)"
      properties:
        nu0: {type: number, minimum: 0.5, maximum: 0.7, x-message: "scaling[].nu0 must be in [0.5, 0.7] and in the grid"}
        theta: {type: number, minimum: 0, maximum: 60, x-message: "scaling[].theta must be in [0, 60] deg and in the grid"}
        runs:
          type: array
          minItems: 1
          items: {type: string, minLength: 1, x-message: "scaling[].runs are run folders (raw outputs, or records with inputs: records)"}
  dry_controls:
    type: array
    default: []
    x-message: "dry_controls is a list of dry control run folders or records (cases/yade/avalanche.py --set fluid=none), analysed by postproc.dry and shown in the report beside the immersed runs"
    items: {type: string, minLength: 1, x-message: "dry_controls[] are run folders or records of fluid=none runs"}
  container:
    type: string
    default: containers/immersed.sif
    x-message: "container is the path (or URI) of the Apptainer image built from containers/apptainer.def"
  resources:
    type: object
    additionalProperties: false
    default: {}
    x-message: "resources has the keys prepare, run, repose, analyse (each {threads, mem_mb, runtime})"
    properties:
      prepare: {$ref: "#/$defs/res"}
      run: {$ref: "#/$defs/res"}
      repose: {$ref: "#/$defs/res"}
      analyse: {$ref: "#/$defs/res"}
$defs:
  res:
    type: object
    additionalProperties: false
    x-message: "a resource entry has threads (>= 1), mem_mb (>= 100) and runtime (minutes, >= 1)"
    properties:
      threads: {type: integer, minimum: 1, x-message: "threads must be an integer >= 1"}
      mem_mb: {type: integer, minimum: 100, x-message: "mem_mb must be an integer >= 100"}
      runtime: {type: integer, minimum: 1, x-message: "runtime (minutes) must be an integer >= 1"}
