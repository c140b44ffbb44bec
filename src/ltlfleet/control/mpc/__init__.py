"""The communication-free MPC of eq. (3).

Problem data, CasADi OCP, solver, smooth distances, checks, the passing rule.
"""
