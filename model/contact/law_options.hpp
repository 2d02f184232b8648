#pragma once
// The options and constants of the contact laws that need no vector type (contact_law.hpp), so that the
// SIMD kernels (contact_kernel.hpp) can name them without including Eigen.
namespace dem {

// How the tensile part of the normal damping near separation is treated (docs/theory.md, the contact model).
enum class TensileDamping { keep, clip };

// What a law's tangential history holds, and so how its tangential force answers a change of the
// overlap while the contact sticks (docs/theory.md, tangential history):
//   total_displacement: Ft = -St(dn) xi, a function of the current overlap and displacement xi;
//   incremental_force:  dFt = -St(dn) vt dt, so Ft keeps the stiffness of the overlap it was built at.
// The law-specific catalogue cases check each law against the closed form of its own kind.
enum class TangentialSpring { total_displacement, incremental_force };

// sqrt(5/6), the EDEM damping prefactor (Tsuji et al. 1992 form as given in the EDEM theory guide).
inline constexpr double sqrt_5_6 = 0.91287092917527685576;

}  // namespace dem
