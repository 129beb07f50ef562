"""Time phase: advance the clock and choose the next step on the device (no host sync).

dt = cfl h / (c + |v|max): the elastic P-wave speed plus the fastest particle
bounds the distance information travels per step to cfl cells (Courant,
Friedrichs & Lewy 1928; for MPM e.g. de Vaucorbeil et al. 2020, Adv. Appl.
Mech. 53, 185, sec. 5.3).
"""

import warp as wp

from kernels.slots import DIAG_FORCE, DIAG_FORCE_STEP, DIAG_RADIUS, DIAG_RADIUS_STEP, N_STRIPED, N_STRIPES, STRIPED

wp.set_module_options({"enable_backward": False})


@wp.kernel
def advance_clock(
    # model
    cfl: float,
    h: float,              # node spacing [um]
    wave_speed: float,     # largest elastic P-wave speed of the materials [um/ns]
    dt_max: float,         # upper bound on the step [ns]
    # state in/out: the clock and the step size live on the device
    time: wp.array(dtype=wp.float64),   # [0] simulated time [ns], float64 to keep ulps << dt
    step: wp.array(dtype=wp.int64),     # [0] completed steps
    dt: wp.array(dtype=float),          # [0] step just taken -> next step [ns]
    vmax2: wp.array(dtype=float),       # partial max |v|^2 of the step just taken; reset
    stripes: wp.array2d(dtype=float),   # partial energy sums of the step; folded into diag, reset
    diag: wp.array(dtype=float),
):
    """One block folds the N_STRIPES partial sums with tile reductions (launch_tiled, dim=[1],
    block_dim=N_STRIPES); lane 0 then writes the clock. On the CPU the block is one thread and
    the reductions run in stripe order, as the serial loop did."""
    _blk, lane = wp.tid()
    v2 = wp.tile_max(wp.tile_load(vmax2, shape=N_STRIPES))[0]
    acc = wp.vector(dtype=float, length=N_STRIPED)
    for slot in range(N_STRIPED):
        acc[slot] = wp.tile_sum(wp.tile_load(stripes, shape=(1, N_STRIPES), offset=(slot, 0)))[0]
    # every lane has read its stripes (the reductions synchronise the block) before any is reset
    wp.tile_store(vmax2, wp.tile_zeros(shape=N_STRIPES, dtype=float))
    for slot in range(N_STRIPED):
        wp.tile_store(stripes, wp.tile_zeros(shape=(1, N_STRIPES), dtype=float), offset=(slot, 0))
    if lane == 0:
        time[0] = time[0] + wp.float64(dt[0])
        step[0] = step[0] + wp.int64(1)
        for slot in range(N_STRIPED):
            diag[STRIPED[slot]] = diag[STRIPED[slot]] + acc[slot]
        dt[0] = wp.min(cfl * h / (wave_speed + wp.sqrt(v2)), dt_max)
        diag[DIAG_FORCE] = diag[DIAG_FORCE_STEP]
        diag[DIAG_RADIUS] = diag[DIAG_RADIUS_STEP]
        diag[DIAG_FORCE_STEP] = 0.0
        diag[DIAG_RADIUS_STEP] = 0.0
