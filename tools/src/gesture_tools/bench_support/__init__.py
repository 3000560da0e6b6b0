"""The per-component measurements that `make bench` (`python -m bench`) reports.

    planning   NOVA's planning of the benchmark speech (`bench_generation`)
    kinematic  the animator's kinematic realization of a dense script (`bench_kinematic`)
    export     the animator's exporters on a synthetic motion (`bench_export`, `bench_all`)
    dynamic    a 58 s MuJoCo simulation against bare `mj_step` (`bench_dynamic`)

Each module also runs alone (`python -m gesture_tools.bench_support.<module>`).
"""
