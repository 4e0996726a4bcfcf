#pragma once
// Version of the engine's physics and numerics. It is part of every run's identity in the
// database: bump it with any change that alters trajectories (force law, integrator,
// summation order, defaults), and runs of the old engine are no longer reused.

namespace sweep::engine {

inline constexpr int kEngineVersion = 4;  // 4: RandomStream replaces std distributions

}  // namespace sweep::engine
