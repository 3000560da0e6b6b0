"""Tooling around NOVA and the animator that neither service runs, so neither ships it.

One idea per package:

    demo           the seeded generator of the demo corpora and profiles (`nova/data/corpora`,
                   `nova/data/profiles`), with its own authored data (`demo/data`)
    evaluation     `make eval`: style recognizability, fidelity and stroke timing on novel texts
    launch         both services as real processes on free ports (evaluation, bench, e2e tests)
    synthetic      synthetic inputs for tests and benchmarks: a speech, a profile, scripts, a motion
    bench_support  the per-component measurements that `make bench` (the root `bench/`) reports
    sim            the animator's gain tuning (writes `animator/data/gains`), the simulation report
"""
