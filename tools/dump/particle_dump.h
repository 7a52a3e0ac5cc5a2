#pragma once
/// @file particle_dump.h
/// A particle system's state as files the tools of the field read without Surge: NumPy
/// `.npy` arrays (`numpy.load`) and legacy VTK PolyData (ParaView, VisIt, `vtk` in Python).
/// Particles are in the system's current (sorted) order, which changes between steps: the
/// index of a particle is not an identity across frames.

#include <string>

#include "surge/particle_system.h"

namespace surge::dump {

/// Writes `prefix` + "_position.npy" (float32, N x 2), "_velocity.npy" (float32, N x 2),
/// "_flags.npy" (uint32, N), "_weight.npy" (float32, N) and "_group.npy" (int32, N: the
/// group's slot, -1 for none). Throws std::runtime_error naming a file it cannot write.
void writeNpyFrame(const std::string& prefix, const ParticleSystem& particles);

/// Writes `path` as legacy VTK PolyData, binary: the particles as vertices at z = 0 with
/// point data velocity (vectors), weight, flags and group. Throws std::runtime_error when
/// it cannot write the file.
void writeVtkFrame(const std::string& path, const ParticleSystem& particles, const std::string& title);

}  // namespace surge::dump
