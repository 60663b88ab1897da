"""Smoothing kernels as plain scalar functions plus their exact constants.

``Kernel`` carries what the loops need as numbers (id, h, support radius R,
normalisation constant C); ``kernel_wf`` is the compiled scalar dispatch used inside
every pair loop. See METHOD.md section 1.2.
"""

from shipsph.kernels.base import (
    GAUSSIAN,
    WENDLAND,
    Kernel,
    kernel_f,
    kernel_w,
    kernel_wf,
    make_kernel,
)

__all__ = ["Kernel", "make_kernel", "kernel_wf", "kernel_w", "kernel_f", "GAUSSIAN", "WENDLAND"]
