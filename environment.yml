# conda-forge environment for the whole stickslip pipeline: the core dependencies of
# pyproject.toml plus its [workflow] and [plot] extras (tests/test_packaging.py checks
# that the lists agree).  For SLURM add snakemake-executor-plugin-slurm.
name: stickslip
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - numpy=2.4.6
  - numba=0.68.1
  - scipy=1.17.1
  - xarray=2026.9.0
  - netcdf4=1.7.5
  - tqdm=4.70.2
  - dask=2026.11.0
  - distributed=2026.11.0
  - matplotlib=3.11.2
  - snakemake=9.27.1
  - pyyaml=6.0.4
  - jsonschema=4.26.0
  - pip
  - pip:
      - -e .
