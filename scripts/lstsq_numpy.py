#!/usr/bin/env python3
"""numpy.linalg.lstsq on the regression of crates/ferrocam/benches/identify.rs
(least_squares_order_30): the same data (same 64-bit LCG), the same order-30 ARX
regression of 19 970 x 60. Prints the median time in ms of the solve alone, wall clock
and CPU time of this process (the latter less disturbed by other jobs on a shared machine)."""
import sys
import time

import numpy as np

N, ORDER, MASK = 20_000, 30, (1 << 64) - 1


def data(seed):
    state = seed

    def nxt():
        nonlocal state
        state = (state * 6364136223846793005 + 1442695040888963407) & MASK
        return state

    u = np.zeros(N)
    bit = 1.0
    for k in range(N):
        if k % 10 == 0:
            bit = 1.0 if nxt() >> 63 == 1 else -1.0
        u[k] = bit
    y = np.zeros(N)
    for k in range(1, N - 1):
        noise = (nxt() >> 11) / float(1 << 53) - 0.5
        y[k + 1] = (1.4453 * y[k] - 0.4596 * y[k - 1] + 0.1915 * u[k] - 0.1770 * u[k - 1]
                    + 0.01 * noise)
    return u, y


def regression(u, y, n):
    rows = N - n
    cols = [y[n - 1 - j:n - 1 - j + rows] for j in range(n)]
    cols += [u[n - 1 - j:n - 1 - j + rows] for j in range(n)]
    return np.column_stack(cols), y[n:]


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    u, y = data(1)
    phi, target = regression(u, y, ORDER)
    theta = np.linalg.lstsq(phi, target, rcond=None)[0]
    times, cpu = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        np.linalg.lstsq(phi, target, rcond=None)
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    print(f"numpy {np.__version__} lstsq {phi.shape[0]}x{phi.shape[1]}: "
          f"median {1e3 * float(np.median(times)):.3f} ms over {repeats} runs "
          f"(CPU time {1e3 * float(np.median(cpu)):.3f} ms); a_1 = {theta[0]:.6f}")


if __name__ == "__main__":
    main()
