"""Synthetic inputs for tests and benchmarks, deterministic and written for this project.

speech    the 58 s benchmark speech (`bench_speech`) and a lookup table of its tags
profile   a realistic-sized synthetic GestureProfile (`synthetic_profile`)
lookup_analyzer  a phrase-lookup speech analysis (`LookupAnalyzer`): no lemma or tag tables
scripts   gesture scripts built by hand (`gesture`, `script_of`, `dense_script`)
motion    a sampled motion of the animator's skeleton (`demo_motion`)
"""
