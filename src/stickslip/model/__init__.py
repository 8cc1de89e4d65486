"""Layer 1, the model: the system value, its parameters and units, CF metadata and NetCDF I/O.

Imports nothing above it (numpy, xarray and netCDF4 only).
"""
