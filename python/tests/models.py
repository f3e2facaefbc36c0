"""The papers' equations written out again in numpy, independently of the C++ library (for the scipy tests).

Cardan gyro (Smolitsky 1967, eqs. 1.1-1.2, 1.4), state (alpha, beta, alpha_dot, beta_dot):
    f a'' + f' a' b' + (Omega cos b + omega p) b' + omega F_a = 0
    P b'' - f'/2 a'^2 - (Omega cos b + omega p) a' + omega F_b = 0
    f = Q - R sin^2 b, kappa = a - sin phi, Phi = kappa sin b - cos phi cos a cos b,
    cos g = sin phi sin b + cos phi cos a cos b, Psi = (R cos^2 g + S cos^2 phi sin^2 a)/2,
    p = (R - P) cos phi cos a - 2 R cos b cos g, F = Omega Phi + omega Psi,
    first integral f a'^2 + P b'^2 + 2 omega F.
Gyrocompass (Vasilenko & Yanishevsky 1968, eq. 2.1): x' = (A0 + mu omega sin(omega t) K) x.
"""

import numpy as np


class Cardan:
    def __init__(self, P=1.2, Q=1.5, R=1.1, S=0.2, a=0.0, phi=0.5, omega=1.0, Omega=1.0e4):
        self.P, self.Q, self.R, self.S, self.a = P, Q, R, S, a
        self.phi, self.omega, self.Omega = phi, omega, Omega
        self.kappa = a - np.sin(phi)

    def f(self, b):
        return self.Q - self.R * np.sin(b) ** 2

    def df(self, b):
        return -2 * self.R * np.sin(b) * np.cos(b)

    def cos_gamma(self, a, b):
        return np.sin(self.phi) * np.sin(b) + np.cos(self.phi) * np.cos(a) * np.cos(b)

    def Phi(self, a, b):
        return self.kappa * np.sin(b) - np.cos(self.phi) * np.cos(a) * np.cos(b)

    def Phi_a(self, a, b):
        return np.cos(self.phi) * np.sin(a) * np.cos(b)

    def Phi_b(self, a, b):
        return self.kappa * np.cos(b) + np.cos(self.phi) * np.cos(a) * np.sin(b)

    def Psi(self, a, b):
        return 0.5 * (self.R * self.cos_gamma(a, b) ** 2 + self.S * np.cos(self.phi) ** 2 * np.sin(a) ** 2)

    def Psi_a(self, a, b):
        dcg = -np.cos(self.phi) * np.sin(a) * np.cos(b)
        return self.R * self.cos_gamma(a, b) * dcg + self.S * np.cos(self.phi) ** 2 * np.sin(a) * np.cos(a)

    def Psi_b(self, a, b):
        dcg = np.sin(self.phi) * np.cos(b) - np.cos(self.phi) * np.cos(a) * np.sin(b)
        return self.R * self.cos_gamma(a, b) * dcg

    def p(self, a, b):
        return (self.R - self.P) * np.cos(self.phi) * np.cos(a) - 2 * self.R * np.cos(b) * self.cos_gamma(a, b)

    def F(self, a, b):
        return self.Omega * self.Phi(a, b) + self.omega * self.Psi(a, b)

    def rhs(self, t, x):
        a, b, ad, bd = x
        G = self.Omega * np.cos(b) + self.omega * self.p(a, b)
        Fa = self.Omega * self.Phi_a(a, b) + self.omega * self.Psi_a(a, b)
        Fb = self.Omega * self.Phi_b(a, b) + self.omega * self.Psi_b(a, b)
        add = -(self.df(b) * ad * bd + G * bd + self.omega * Fa) / self.f(b)
        bdd = (0.5 * self.df(b) * ad**2 + G * ad - self.omega * Fb) / self.P
        return np.array([ad, bd, add, bdd])

    def first_integral(self, x):
        a, b, ad, bd = x
        return self.f(b) * ad**2 + self.P * bd**2 + 2 * self.omega * self.F(a, b)

    def compensating(self, a0, b0):
        """x(0) of the compensating push: chi = (Phi_b, -Phi_a)/cos(beta0), rates omega chi (1.9)."""
        c = np.cos(b0)
        return np.array([a0, b0, self.omega * self.Phi_b(a0, b0) / c, -self.omega * self.Phi_a(a0, b0) / c])


def gyrocompass_A(t, g=1.0, nu=0.3, p=0.8, mu=0.1, omega=1.0):
    A0 = np.array([[0, g, 0, 0], [-nu**2 / g, 0, 0, 0], [0, 0, 0, -p**2 / g], [0, 0, g, 0]], dtype=float)
    K = np.array([[0, 0, 0, -1], [0, 0, -1, 0], [0, 1, 0, 0], [1, 0, 0, 0]], dtype=float)
    return A0 + mu * omega * np.sin(omega * t) * K
