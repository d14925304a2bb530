// The paper's first verification case (§6.1, docs/model.md §9): a clamped cantilever with a tip
// force, on the Table 1 lattices, for both models and both readings of "mx x my".
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "lsma/io/deck.hpp"

namespace lsma {

struct CantileverCase {
  ElementModel model = ElementModel::lsma;
  int mx = 400, my = 4;            // the lattice as the paper names it
  std::string reading = "points";  // "points": mx x my lattice points; "cells": mx x my cells
  DiagonalPattern diagonal = DiagonalPattern::alternating;
};

struct CantileverRow {
  CantileverCase c;
  int nodes = 0, springs = 0;
  double tip_deflection = 0;          // mean v over the free end [m]
  double tip_rotation_section = 0;    // -du/dy fitted over the free end [rad]
  double tip_rotation_phi = 0;        // mean phi over the free end [rad] (0 for cst)
  double error_percent = 0;           // |delta - delta_theory| / delta_theory * 100
  double rotation_error_percent = 0;  // of the section rotation
};

/// Beam data of §6.1: l = 1, h = b = 0.01 m, E = 200 GPa, nu = 0.22, F = 10 N.
struct CantileverData {
  double l = 1.0, h = 0.01, b = 0.01, E = 200e9, nu = 0.22, F = 10.0;
  double EI() const { return E * b * h * h * h / 12.0; }
  double theory_deflection() const { return F * l * l * l / (3.0 * EI()); }
  double theory_rotation() const { return F * l * l / (2.0 * EI()); }
};

/// The deck of one case: <data>/examples/cantilever/cantilever.toml (plane stress, thickness
/// b, left end fixed in u, v, phi, the total force F split over the right end's lattice
/// points; data_dir()) with the case's model, counts, count reading and diagonal pattern.
Deck cantilever_deck(const CantileverCase& c);

CantileverRow run_cantilever(const CantileverCase& c);

struct StudyReport {
  std::string name;
  std::string json;      // written to DIR/<name>.json
  std::string markdown;  // written to DIR/<name>.md and into the combined report
  std::vector<std::pair<std::string, std::string>> files;  // further files: (name in DIR, content)
};

/// Every Table 1 lattice x model x reading x diagonal, plus convergence rows.
StudyReport cantilever_study();

}  // namespace lsma
