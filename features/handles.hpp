#pragma once
// Handles and tunnels of a closed surface: its genus, a short homology basis of 2g loops on the
// surface, each classified as a handle loop (it bounds in the solid: around the handle's material)
// or a tunnel loop (it bounds outside the solid: around the hole), and, for every loop that goes
// around a hole, an interior loop h (the loop moved into the material, checked to lie inside)
// that a caging loop through the hole links (the certificate verify_handle).
//
// Method (docs/handles.md): the greedy system of loops of Erickson and Whittlesey from several
// base points (a shortest-path tree, a cotree of largest loop lengths, the 2g leftover edges;
// each loop trimmed to its cycle), the shortest loops that are independent in Z2 homology kept
// (coordinates by the intersection numbers with the dual cycles of one tree-cotree split); each
// loop classified by the exact linking numbers of its pushoffs into and out of the solid
// (Alexander duality: a loop bounds in the solid exactly when its inner pushoff links no outer
// pushoff of the basis).

#include "cagebench/geometry/types.hpp"

#include <cstddef>
#include <vector>

namespace cagebench {

enum class SurfaceLoopKind {
  kHandle,  // bounds in the solid (null-homologous inside): goes around the material
  kTunnel,  // bounds outside the solid: goes around the hole
  kMixed,   // neither (a sum of both kinds)
};

// A loop of the basis: a cycle of surface edges.
struct SurfaceHomologyLoop {
  SurfaceLoopKind kind = SurfaceLoopKind::kMixed;
  std::vector<int> vertices;  // surface vertices in order; the last joins the first
  Polyline points;            // their positions
  double length = 0;          // metres, the closing edge included
};

// A closed polygon inside the object around which the material closes (h of the certificate).
struct InteriorLoop {
  std::size_t surface_loop = 0;  // the loop (of HandleAnalysis::loops) it was moved in from
  Polyline points;               // closed: the last point joins the first
  bool inside = false;           // checked exactly: no segment meets the surface, a vertex inside
  double clearance = 0;          // its distance to the surface (0 when not inside)
  int lk_handle_loop = 0;        // lk with the outer pushoff of a handle loop (0: none links)
};

struct HandleOptions {
  // Loops of the basis shorter than this (metres) are tiny spurious tunnels (topological noise of
  // a scan) and left out; 0 = the default, kDefaultMinTunnelFraction of the bounding-box
  // diagonal.
  double min_tunnel_size = 0;
  // Base points of the greedy systems (spread by farthest-point sampling); more find shorter
  // loops on larger meshes at proportional cost.
  int base_points = 8;
};
constexpr double kDefaultMinTunnelFraction = 0.02;

struct HandleAnalysis {
  int genus = 0;                           // total over the surface's components
  int components = 0;                      // edge-connected components of faces
  double min_tunnel_size = 0;              // the one used (metres)
  std::vector<SurfaceHomologyLoop> loops;  // the basis less the spurious loops, shortest first
  std::size_t spurious_loops = 0;          // basis loops shorter than min_tunnel_size
  std::vector<InteriorLoop> interior;      // one for each kept tunnel or mixed loop

  // Loops of a kind among `loops`.
  std::size_t count(SurfaceLoopKind kind) const;
};

// The handle analysis of a closed, manifold, outward-oriented surface (what `info` calls solid).
// Deterministic. Throws InputError for a surface with a boundary edge or a non-manifold edge.
// Cost: base_points shortest-path trees and cotrees (O(n log n) each), plus (2g)^2 linking
// numbers of short loops and a few nearest-point queries per vertex of each interior loop.
HandleAnalysis find_handles(const SurfaceMesh& surface, const HandleOptions& options = {});

}  // namespace cagebench
