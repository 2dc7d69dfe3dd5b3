#!/usr/bin/env python3
"""Reference continuous-wavelet coefficients for tests/analysis/test_signals.cc.

Independent of analysis/wavelet.cc: the symlet-7 filter and wavelet function come from
PyWavelets (Debian package python3-pywt, 1.1.1: pywt.Wavelet('sym7').rec_lo and .wavefun, its
successive-approximation cascade, whose pointwise error halves with each level; levels 13 and 14
are combined by Richardson extrapolation, psi = 2 psi_14 - psi_13, which agrees with the exact
dyadic values to ~4e-6), the Morlet wavelet from its closed form, and the transform is a direct
sum in numpy over the whole record (the C++ code uses an FFT correlation and truncates Morlet at
|t| <= 6a):

    W(a, t_n) = (dt / sqrt(a)) * sum_m x_m conj(psi((t_m - t_n) / a)),

with the symlet centred on its support [0, 13], psi(u + 6.5), as analysis/wavelet.h defines it.

Run from this folder:  /usr/bin/python3 make_wavelet_reference.py
Writes sym7_filter.csv and cwt_reference.csv.
"""
import numpy as np
import pywt

dt = 0.01
n = 256
t = dt * np.arange(n)
# Two tones and a planted Gaussian burst.
x = (np.sin(2 * np.pi * 3.0 * t) + 0.5 * np.sin(2 * np.pi * 11.0 * t)
     + 2.0 * np.exp(-0.5 * ((t - 1.6) / 0.03) ** 2))
scales = [0.02, 0.05, 0.1, 0.2, 0.4]

w = pywt.Wavelet('sym7')
with open('sym7_filter.csv', 'w') as f:
    f.write('k,h\n')
    for k, v in enumerate(w.rec_lo):
        f.write('%d,%.17g\n' % (k, v))

_, psi_13, grid = w.wavefun(level=13)
_, psi_14, _ = w.wavefun(level=14)
psi_s = 2 * psi_14[::2] - psi_13


def sym7(u):
    return np.interp(u + 6.5, grid, psi_s, left=0.0, right=0.0)


def morlet(u):
    return np.pi ** -0.25 * np.exp(6j * u) * np.exp(-0.5 * u * u)


with open('cwt_reference.csv', 'w') as f:
    f.write('wavelet,scale,n,re,im\n')
    for name, psi in (('sym7', sym7), ('morlet', morlet)):
        for a in scales:
            for i in range(n):
                u = (t - t[i]) / a
                c = dt / np.sqrt(a) * np.sum(x * np.conj(psi(u)))
                f.write('%s,%.17g,%d,%.17g,%.17g\n' % (name, a, i, np.real(c), np.imag(c)))
