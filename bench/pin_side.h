// bench/pin_side.h -- the driver's view of Pinocchio (see pin_side.cpp).
#pragma once
struct PinSide;
#define BENCH_R_COEFF 0.5   // the impulse case's restitution coefficient (kinlog's r_coeff input: case.h)
PinSide* pin_load(const char* model_path);
int pin_nq(const PinSide*);
int pin_nv(const PinSide*);
int pin_njoints(const PinSide*);
void pin_call(PinSide*, const double* q, const double* v, const double* a);   // the algorithm, out of line
const double* pin_tau(const PinSide*);
const double* pin_ddq(const PinSide*);
// column-major: data.M (crba, upper triangle), the 6 x nv Jacobian or dJ/dt, data.Ag (ccrba) or data.C (Coriolis)
const double* pin_matrix(const PinSide*);
const double* pin_vector(const PinSide*, int which);   // hg (ccrba); dq_after, impulse_c (impulseDynamics)
double pin_derivative(const PinSide*, int which, int r, int c);   // 0 dtau_dq, 1 dtau_dv, 2 ddq_dq, 3 ddq_dv
void pin_pose(const PinSide*, int joint, double X[12]);   // data.oMi[joint] as kinlog's R row-major, p
const char* pin_mode();
