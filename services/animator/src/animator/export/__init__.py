"""Exporters: a `SampledMotion` as glTF 2.0 (.glb), BVH, or a JSON clip document.

Each exporter converts from the internal frame (Z up, facing +X, left +Y; DESIGN.md §5) with
the one conversion in `animator.frames`.
"""
