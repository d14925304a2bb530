// The words of the input deck: every enum that a deck reads or that summary.json prints,
// each with ONE name table. Parsing (name -> value) and printing (value -> name) are both
// read off that table by one generic pair, parse_name<E> and name_of<E>, so a name cannot be
// accepted under one spelling and echoed under another. The folders that use these values
// (fem/, mesh/, bc/, fracture/, io/) include this header instead of defining their own.
//
// Adding an enum: define it here and specialise Vocabulary<E> with its table; to_string,
// parse_name and name_list then work for it.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace lsma {

template <class E>
struct Named {
  E value;
  std::string_view name;
};

/// Specialised per enum: `static constexpr std::array<Named<E>, N> names`, in the order in
/// which messages list them.
template <class E>
struct Vocabulary;

template <class E>
concept NamedEnum = requires {
  Vocabulary<E>::names;
};

/// The name of v ("?" for a value outside the table, which a well-formed program never has).
template <NamedEnum E>
constexpr std::string_view name_of(E v) {
  for (const auto& n : Vocabulary<E>::names)
    if (n.value == v) return n.name;
  return "?";
}

/// The value named `name`, or nullopt.
template <NamedEnum E>
constexpr std::optional<E> parse_name(std::string_view name) {
  for (const auto& n : Vocabulary<E>::names)
    if (n.name == name) return n.value;
  return std::nullopt;
}

/// The valid names, quoted and comma separated: "\"lsma\", \"cst\", \"born\", \"opt\"".
template <NamedEnum E>
std::string name_list() {
  std::string s;
  for (const auto& n : Vocabulary<E>::names)
    s.append(s.empty() ? "\"" : ", \"").append(n.name).append("\"");
  return s;
}

template <NamedEnum E>
std::string to_string(E v) {
  return std::string(name_of(v));
}

// --- the model ----------------------------------------------------------------------------

/// Which element the lattice is mapped from (fem/element_model.hpp explains each).
enum class ElementModel { lsma, cst, born, opt };
template <>
struct Vocabulary<ElementModel> {
  static constexpr std::array<Named<ElementModel>, 4> names{{{ElementModel::lsma, "lsma"},
                                                             {ElementModel::cst, "cst"},
                                                             {ElementModel::born, "born"},
                                                             {ElementModel::opt, "opt"}}};
};
/// Whether phi is a degree of freedom of the model (lsma and opt; not cst or born).
constexpr bool has_rotation(ElementModel m) {
  return m == ElementModel::lsma || m == ElementModel::opt;
}

/// Plane state of the elasticity matrix (fem/material.hpp).
enum class PlaneState { stress, strain };
template <>
struct Vocabulary<PlaneState> {
  static constexpr std::array<Named<PlaneState>, 2> names{
      {{PlaneState::stress, "stress"}, {PlaneState::strain, "strain"}}};
};

// --- the mesh -----------------------------------------------------------------------------

enum class MeshKind { rectangle, gmsh };
template <>
struct Vocabulary<MeshKind> {
  static constexpr std::array<Named<MeshKind>, 2> names{
      {{MeshKind::rectangle, "rectangle"}, {MeshKind::gmsh, "gmsh"}}};
};

/// How a cell of the structured rectangle is cut (mesh/structured_mesh.hpp).
enum class DiagonalPattern { one_way, alternating, crossed };
template <>
struct Vocabulary<DiagonalPattern> {
  static constexpr std::array<Named<DiagonalPattern>, 3> names{
      {{DiagonalPattern::one_way, "one-way"},
       {DiagonalPattern::alternating, "alternating"},
       {DiagonalPattern::crossed, "crossed"}}};
};

/// How a [sets] entry selects its points.
enum class SetKind { group, box, nearest };
template <>
struct Vocabulary<SetKind> {
  static constexpr std::array<Named<SetKind>, 3> names{
      {{SetKind::group, "group"}, {SetKind::box, "box"}, {SetKind::nearest, "nearest"}}};
};

// --- boundary conditions and histories ----------------------------------------------------

/// A degree of freedom of a lattice point, in the DOF order (u, v, phi).
enum class Dof { u = 0, v = 1, phi = 2 };
template <>
struct Vocabulary<Dof> {
  static constexpr std::array<Named<Dof>, 3> names{
      {{Dof::u, "u"}, {Dof::v, "v"}, {Dof::phi, "phi"}}};
};

enum class LoadKind { total, nodal, traction, follower };
template <>
struct Vocabulary<LoadKind> {
  static constexpr std::array<Named<LoadKind>, 4> names{{{LoadKind::total, "total"},
                                                         {LoadKind::nodal, "nodal"},
                                                         {LoadKind::traction, "traction"},
                                                         {LoadKind::follower, "follower"}}};
};

/// The shape of a history (bc/time_function.hpp).
enum class TimeFunctionKind { constant, ramp, step, table };
template <>
struct Vocabulary<TimeFunctionKind> {
  static constexpr std::array<Named<TimeFunctionKind>, 4> names{
      {{TimeFunctionKind::constant, "constant"},
       {TimeFunctionKind::ramp, "ramp"},
       {TimeFunctionKind::step, "step"},
       {TimeFunctionKind::table, "table"}}};
};

/// What a prescribed history gives: the displacement, or the velocity (bc/histories.hpp).
enum class MotionKind { displacement, velocity };
template <>
struct Vocabulary<MotionKind> {
  static constexpr std::array<Named<MotionKind>, 2> names{
      {{MotionKind::displacement, "displacement"}, {MotionKind::velocity, "velocity"}}};
};

// --- analysis, fracture, probes -----------------------------------------------------------

enum class AnalysisType { static_solve, dynamic, relaxation, nonlinear, sequentially_linear };
template <>
struct Vocabulary<AnalysisType> {
  static constexpr std::array<Named<AnalysisType>, 5> names{
      {{AnalysisType::static_solve, "static"},
       {AnalysisType::dynamic, "dynamic"},
       {AnalysisType::relaxation, "relaxation"},
       {AnalysisType::nonlinear, "nonlinear"},
       {AnalysisType::sequentially_linear, "sequentially_linear"}}};
};

/// The PETSc solver of a static analysis under mpirun (parallel/petsc_static_solve.hpp):
/// conjugate gradients with algebraic multigrid (PCGAMG), or MUMPS's sparse LU.
enum class DistributedSolver { cg_amg, direct };
template <>
struct Vocabulary<DistributedSolver> {
  static constexpr std::array<Named<DistributedSolver>, 2> names{
      {{DistributedSolver::cg_amg, "cg_amg"}, {DistributedSolver::direct, "direct"}}};
};

/// The objective spring forces of a nonlinear analysis (docs/large_deformation.md).
enum class NonlinearForces { element, node_frame };
template <>
struct Vocabulary<NonlinearForces> {
  static constexpr std::array<Named<NonlinearForces>, 2> names{
      {{NonlinearForces::element, "element"}, {NonlinearForces::node_frame, "node_frame"}}};
};

/// How the VTU files store their arrays (output/vtk_xml.hpp): inline ASCII text, or raw binary
/// appended after the XML, zlib-compressed (VTK's vtkZLibDataCompressor).
enum class VtuFormat { binary, ascii };
template <>
struct Vocabulary<VtuFormat> {
  static constexpr std::array<Named<VtuFormat>, 2> names{
      {{VtuFormat::binary, "binary"}, {VtuFormat::ascii, "ascii"}}};
};

/// The floating-point type of a binary VTU file's arrays (output/vtk_xml.hpp): Float32 (the
/// doubles rounded to nearest, half the bytes) or Float64 (exact). Integer arrays keep theirs.
enum class VtuPrecision { float32, float64 };
template <>
struct Vocabulary<VtuPrecision> {
  static constexpr std::array<Named<VtuPrecision>, 2> names{
      {{VtuPrecision::float32, "float32"}, {VtuPrecision::float64, "float64"}}};
};

/// The strain a spring's critical strain is compared with (fracture/break_pass.hpp).
enum class StrainMeasure { normal, principal };
template <>
struct Vocabulary<StrainMeasure> {
  static constexpr std::array<Named<StrainMeasure>, 2> names{
      {{StrainMeasure::normal, "normal"}, {StrainMeasure::principal, "principal"}}};
};

/// The equivalent strain that drives a softening material's damage (fracture/softening.hpp).
enum class SofteningMeasure { principal_strain, rankine };
template <>
struct Vocabulary<SofteningMeasure> {
  static constexpr std::array<Named<SofteningMeasure>, 2> names{
      {{SofteningMeasure::principal_strain, "principal_strain"},
       {SofteningMeasure::rankine, "rankine"}}};
};

/// The rate law of a softening material's tensile strength (fracture/dynamic_increase.hpp).
enum class RateLaw { none, fib_mc2010 };
template <>
struct Vocabulary<RateLaw> {
  static constexpr std::array<Named<RateLaw>, 2> names{
      {{RateLaw::none, "none"}, {RateLaw::fib_mc2010, "fib_mc2010"}}};
};

/// What a probe reads (run/probes.hpp): a displacement statistic, a section's rotation, or a
/// force summed over the set: the reactions of its supports and motions, or the internal
/// forces the rest of the lattice exerts on it.
enum class ProbeQuantity {
  u,
  v,
  phi,
  section_rotation,
  reaction_x,
  reaction_y,
  reaction_moment,
  internal_x,
  internal_y,
  internal_moment
};
template <>
struct Vocabulary<ProbeQuantity> {
  static constexpr std::array<Named<ProbeQuantity>, 10> names{
      {{ProbeQuantity::u, "u"},
       {ProbeQuantity::v, "v"},
       {ProbeQuantity::phi, "phi"},
       {ProbeQuantity::section_rotation, "section_rotation"},
       {ProbeQuantity::reaction_x, "reaction_x"},
       {ProbeQuantity::reaction_y, "reaction_y"},
       {ProbeQuantity::reaction_moment, "reaction_moment"},
       {ProbeQuantity::internal_x, "internal_x"},
       {ProbeQuantity::internal_y, "internal_y"},
       {ProbeQuantity::internal_moment, "internal_moment"}}};
};
/// A force or moment summed over the set (no statistic applies).
constexpr bool is_force_probe(ProbeQuantity q) {
  return q == ProbeQuantity::reaction_x || q == ProbeQuantity::reaction_y ||
         q == ProbeQuantity::reaction_moment || q == ProbeQuantity::internal_x ||
         q == ProbeQuantity::internal_y || q == ProbeQuantity::internal_moment;
}
/// A moment about the probe's point (`about`).
constexpr bool is_moment_probe(ProbeQuantity q) {
  return q == ProbeQuantity::reaction_moment || q == ProbeQuantity::internal_moment;
}

enum class ProbeStat { mean, min, max };
template <>
struct Vocabulary<ProbeStat> {
  static constexpr std::array<Named<ProbeStat>, 3> names{
      {{ProbeStat::mean, "mean"}, {ProbeStat::min, "min"}, {ProbeStat::max, "max"}}};
};

}  // namespace lsma
