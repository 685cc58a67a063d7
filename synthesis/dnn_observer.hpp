// The two Riccati conditions of the DNN observer of paper 001 (eq. 17), built from the observer data:
//     P_j A_j + A_j^T P_j + P_j R_j P_j + Q_j = 0,   j = 1, 2,   A_1 = A - K1 C,  A_2 = A,
//  R1 = W1* Ls^-1 W1*^T + W2* Lp^-1 W2*^T + Lf^-1 + Lxi1^-1 + K1 Lxi2^-1 K1^T
//  Q1 = delta^2 L1^-1 + delta^2 L2^-1 + 2 f1 Lfbar + lambda_max(Ls) l_sigma I + LK1^-1 + Q0
//  R2 = K1 (C LK1 C^T + Lxi2^-1) K1^T + 2 LK2^-1
//  Q2 = (2 f1 lambda_max(Lfbar) + f2 lambda_max(Lftilde)) I + 2 phi_plus v1 Lu
//       + W1* Ls^-1 W1*^T + W2* Lp^-1 W2*^T + lambda_max(Ls) l_sigma I
// (Ls = Lambda_sigma, Lp = Lambda_phi, ..., the paper's weights; the sign choice A_1 = A - K1 C
// follows from the observer correction +K1 (y - C x^), which gives the error
// dynamics A - K1 C). Every matrix is an interval matrix; the inverses and lambda_max are verified
// enclosures, so R_j and Q_j enclose the exact matrices for all data in the intervals.
// Safe to call in any rounding mode.
#pragma once

#include <array>

#include "numerics/eigen_interval.hpp"

namespace sliver {

struct DnnObserverData {
  IntervalMatrix A;              // n x n, Hurwitz (assumption A1 of the paper)
  IntervalMatrix C;              // p x n output matrix (p = 1 for the paper's SISO plants)
  IntervalMatrix K1;             // n x p observer gain
  IntervalMatrix W1;             // W1*: n x k1 nominal weights of the sigma layer
  IntervalMatrix W2;             // W2*: n x k2 nominal weights of the phi layer
  IntervalMatrix Lambda_sigma;   // k1 x k1, symmetric positive definite
  IntervalMatrix Lambda_phi;     // k2 x k2, symmetric positive definite
  IntervalMatrix Lambda_f;       // n x n
  IntervalMatrix Lambda_xi1;     // n x n (state disturbance weight)
  IntervalMatrix Lambda_xi2;     // p x p (output disturbance weight)
  IntervalMatrix Lambda_1;       // n x n
  IntervalMatrix Lambda_2;       // n x n
  IntervalMatrix Lambda_fbar;    // n x n
  IntervalMatrix Lambda_ftilde;  // n x n
  IntervalMatrix Lambda_K1;      // n x n
  IntervalMatrix Lambda_K2;      // n x n
  IntervalMatrix Lambda_u;       // n x n (Lambda_s^u of the control bound (9))
  IntervalMatrix Q0;             // n x n, positive definite
  Interval delta;                // delta of N_delta = (C^T C + delta I)^-1
  Interval f1;                   // f~1 of the modelling-error bound (10)
  Interval f2;                   // f~2 of (10)
  Interval l_sigma;              // Lipschitz constant of sigma
  Interval phi_plus;             // phi^+ (bound of the phi layer)
  Interval v1;                   // v1 of the control bound (9)
};

// One Riccati condition  P A + A^T P + P R P + Q = 0.
struct DnnRiccatiData {
  IntervalMatrix A, R, Q;
};

// {j = 1, j = 2}. Throws std::invalid_argument naming the field for mismatched sizes, non-finite
// data, and a hypothesis of the paper's Theorem 1 that is not proved for every member of the data:
// A Hurwitz (prove_hurwitz), every Lambda and Q0 symmetric positive definite, delta > 0, and
// f1, f2, l_sigma, phi_plus, v1 >= 0. With these, every R_j and Q_j is positive semidefinite by
// construction (sums of congruences of positive definite matrices and nonnegative multiples of I),
// and Q_1 >= Q0 > 0.
std::array<DnnRiccatiData, 2> dnn_riccati_data(const DnnObserverData& data);

}  // namespace sliver
