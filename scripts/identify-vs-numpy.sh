#!/usr/bin/env bash
# ARX least squares of order 30 on 20 000 samples: ferrocam (faer QR, whole estimate with
# covariance) against numpy.linalg.lstsq (LAPACK gelsd, the solve alone) on the same
# regression, measured back to back in one run. numpy is pinned to one thread; ferrocam
# splits this regression over two threads on a machine of two or more cores
# (`pip install numpy` first).
set -euo pipefail
cd "$(dirname "$0")/.."
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1
bench=$(cargo bench -q -p ferrocam --bench identify 2>/dev/null)
echo "$bench"
numpy=$(python3 scripts/lstsq_numpy.py 30)
echo "$numpy"
# divan prints fastest │ slowest │ median │ mean; the median is the third column.
to_ms() { awk '{v=$1; u=$2; if (u=="µs") v/=1000; else if (u=="s") v*=1000; else if (u=="ns") v/=1e6; printf "%.4f", v}'; }
ours=$(echo "$bench" | grep least_squares_order_30 | awk -F'│' '{print $3}' | to_ms)
theirs=$(echo "$numpy" | sed -E 's/.*median ([0-9.]+) ms.*/\1/')
echo "median: ferrocam ${ours} ms, numpy ${theirs} ms, ratio numpy/ferrocam = $(awk -v a="$theirs" -v b="$ours" 'BEGIN{printf "%.2f", a/b}')"
