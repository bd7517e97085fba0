"""The ground layer: errors, paths, toolchain, builds, variants, sources, register map.

Nothing here imports from any other part of siftqual; every other part may
import from here.
"""
