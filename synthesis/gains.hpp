// Feedback, observer and feedforward gains (floating point, round to nearest; the Riccati-based
// gains come with the verified solution they are computed from).
//
// Conventions: state feedback u = -K x, so the closed loop is A - B K;
// observer  x^' = A x^ + B u + L (y - C x^), error dynamics A - L C.
//  * place_poles: eig(A - B K) = poles. Single input: Ackermann's formula K = e_n^T Ctrb^-1 p(A)
//    (cross-checked; when its achieved poles are off, the Sylvester method below is used instead).
//    Several inputs: the Sylvester-equation method (Bhattacharyya & de Souza 1982): choose a real
//    matrix Lambda with the requested spectrum (2x2 blocks [[a, b], [-b, a]] for a +- ib; a repeated
//    pole beyond the number of inputs is chained into a Jordan block) and G (m x n), solve
//    A X - X Lambda = B G, then K = G X^-1 gives A - B K = X Lambda X^-1. G is drawn from a seeded
//    normal distribution, `trials` times, keeping the X with the smallest condition number (the
//    closed-loop eigenvector matrix, so its condition number bounds the poles' sensitivity): simple,
//    deterministic, robust in the sense of Kautsky-Nichols-Van Dooren's measure but not optimal.
//  * place_observer: L = place_poles(A^T, C^T, poles).K^T (duality).
//  * lqr_gain / lqe_gain: from the CARE (riccati.hpp); the LQE (Kalman-Bucy) gain is the dual CARE
//    A X + X A^T - X C^T V^-1 C X + W = 0, L = X C^T V^-1.
//  * static_feedforward: S such that the output y = C x of dx/dt = (A - B K) x + B S w settles at
//    y = w for a constant reference w: steady state 0 = (A - B K) x + B S w gives
//    y = -C (A - B K)^-1 B S w, so S = -(C (A - B K)^-1 B)^-1 (paper 000's S = 1/(C (-A + B k^T)^-1 b)
//    for one input, with u = S w - k^T x).
#pragma once

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "synthesis/riccati.hpp"

namespace sliver {

struct PlaceOptions {
  int trials = 24;                   // random G drawn by the multi-input method
  unsigned seed = 20240611;          // seed of those draws (results are deterministic)
  double controllability_tol = 1e-12;  // reciprocal condition below this: not controllable
};

struct PlaceResult {
  Eigen::MatrixXd K;                              // m x n, u = -K x
  std::vector<std::complex<double>> achieved;     // eig(A - B K) (float)
  double max_pole_error;                          // max over requested poles of |p - nearest achieved|
  std::string method;                             // "ackermann" or "sylvester"
};

// Throws std::invalid_argument for bad sizes, non-finite data, a pole set that is not closed under
// conjugation or has the wrong count, and an uncontrollable (A, B).
PlaceResult place_poles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const std::vector<std::complex<double>>& poles, const PlaceOptions& options = {});

// Observer gain L (n x p) with eig(A - L C) = poles.
Eigen::MatrixXd place_observer(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                               const std::vector<std::complex<double>>& poles, const PlaceOptions& options = {});

// LQR: the CARE result, whose K is R^-1 B^T X.
CareResult lqr_gain(const IntervalMatrix& A, const IntervalMatrix& B, const IntervalMatrix& Q,
                    const IntervalMatrix& R, const RiccatiOptions& options = {});

// LQE / Kalman-Bucy: process noise intensity W (n x n), measurement noise intensity V (p x p).
struct LqeResult {
  Eigen::MatrixXd L;  // n x p, X C^T V^-1
  CareResult care;    // of the dual CARE (A^T, C^T, W, V); care.X is the error covariance
};
LqeResult lqe_gain(const IntervalMatrix& A, const IntervalMatrix& C, const IntervalMatrix& W,
                   const IntervalMatrix& V, const RiccatiOptions& options = {});

// S = -(C (A - B K)^-1 B)^-1 (C: p x n with p = number of inputs). Throws std::invalid_argument for
// bad sizes or when A - B K or the DC gain C (A - B K)^-1 B is singular.
Eigen::MatrixXd static_feedforward(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                                   const Eigen::MatrixXd& K);

}  // namespace sliver
