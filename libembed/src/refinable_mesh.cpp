#include "embed/refinable_mesh.hpp"

#include "embed/polygon_soup.hpp"

#include <cassert>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace embed {

namespace {
std::uint64_t directed_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}
}  // namespace

RefinableMesh::RefinableMesh(const PolygonSoup& soup) {
  pos_ = soup.points;
  out_.assign(pos_.size(), kInvalid);
  std::unordered_map<std::uint64_t, int> halfedge_of_pair;
  halfedge_of_pair.reserve(soup.faces.size() * 4);
  auto halfedge_for = [&](int a, int b) {
    auto it = halfedge_of_pair.find(directed_key(b, a));
    if (it != halfedge_of_pair.end()) {
      int h = twin(it->second);
      halfedge_of_pair.emplace(directed_key(a, b), h);
      return h;
    }
    int h = num_halfedges();
    to_.push_back(b);
    to_.push_back(a);
    for (int k = 0; k < 2; ++k) {
      next_.push_back(kInvalid);
      prev_.push_back(kInvalid);
      face_.push_back(kInvalid);
    }
    halfedge_of_pair.emplace(directed_key(a, b), h);
    return h;
  };
  for (const auto& f : soup.faces) {
    assert(f.size() == 3);
    const int fi = num_faces();
    int hs[3];
    for (int k = 0; k < 3; ++k) hs[k] = halfedge_for(f[k], f[(k + 1) % 3]);
    for (int k = 0; k < 3; ++k) {
      next_[hs[k]] = hs[(k + 1) % 3];
      prev_[hs[(k + 1) % 3]] = hs[k];
      face_[hs[k]] = fi;
      out_[f[k]] = hs[k];
    }
    face_halfedge_.push_back(hs[0]);
    original_face_.push_back(fi);
  }
  if (!soup.corner_normals.empty()) {
    if (soup.corner_normals.size() != 3 * soup.faces.size())
      throw std::invalid_argument(soup.source + ": " + std::to_string(soup.corner_normals.size()) +
                                  " corner normals for " + std::to_string(soup.faces.size()) + " triangles");
    auto normals = std::make_shared<FileNormals>();
    normals->corners.reserve(soup.faces.size());
    normals->normals.reserve(soup.faces.size());
    for (std::size_t f = 0; f < soup.faces.size(); ++f) {
      const auto& c = soup.faces[f];
      normals->corners.push_back({c[0], c[1], c[2]});
      auto& n = normals->normals.emplace_back();
      for (int k = 0; k < 3; ++k) n[k] = soup.corner_normals[3 * f + k].normalized();
    }
    file_normals_ = std::move(normals);
  }
  // Boundary halfedges: link each to the boundary halfedge leaving its head,
  // and make boundary vertices point at their boundary outgoing halfedge.
  std::vector<int> boundary_out(pos_.size(), kInvalid);
  for (int h = 0; h < num_halfedges(); ++h)
    if (face_[h] == kInvalid) boundary_out[from_vertex(h)] = h;
  for (int h = 0; h < num_halfedges(); ++h) {
    if (face_[h] != kInvalid) continue;
    const int n = boundary_out[to_[h]];
    next_[h] = n;
    prev_[n] = h;
  }
  for (int v = 0; v < num_vertices(); ++v)
    if (boundary_out[v] != kInvalid) out_[v] = boundary_out[v];
}

int RefinableMesh::find_halfedge(int a, int b) const {
  const int start = out_[a];
  if (start == kInvalid) return kInvalid;
  int h = start;
  do {
    if (to_[h] == b) return h;
    h = next_[twin(h)];  // clockwise; works across boundary halfedges too
  } while (h != start);
  return kInvalid;
}

std::array<int, 3> RefinableMesh::face_vertices(int f) const {
  const int h = face_halfedge_[f];
  return {from_vertex(h), to_[h], to_[next_[h]]};
}

Eigen::Vector3d RefinableMesh::face_area_normal(int f) const {
  const auto c = face_vertices(f);
  return (pos_[c[1]] - pos_[c[0]]).cross(pos_[c[2]] - pos_[c[0]]);
}

Eigen::Vector3d RefinableMesh::vertex_normal(int v) const {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  const int start = out_[v];
  int h = start;
  do {
    if (face_[h] != kInvalid) n += face_area_normal(face_[h]);
    h = next_[twin(h)];
  } while (h != start);
  return n;
}

double RefinableMesh::edge_length(int e) const {
  return (pos_[to_[2 * e]] - pos_[to_[2 * e + 1]]).norm();
}

Eigen::Vector3d RefinableMesh::edge_midpoint(int e) const {
  return 0.5 * (pos_[to_[2 * e]] + pos_[to_[2 * e + 1]]);
}

int RefinableMesh::split_edge(int e, double t) {
  assert(!is_boundary_edge(e));
  // Before: h = a->b in f0 = (a,b,c) as h,hn,hp; o = b->a in f1 = (b,a,d) as o,on,op.
  const int h = 2 * e, o = h + 1;
  const int hn = next_[h], hp = next_[hn];
  const int on = next_[o], op = next_[on];
  const int b = to_[h], c = to_[hn], d = to_[on];
  const int f0 = face_[h], f1 = face_[o];
  splits_.push_back({e, to_[o], b, out_[b], face_halfedge_[f0], face_halfedge_[f1]});

  const int m = num_vertices();
  // The midpoint exactly as edge_midpoint() computes it: embeddings replay bit for bit.
  pos_.push_back(t == 0.5 ? edge_midpoint(e) : (1 - t) * pos_[to_[o]] + t * pos_[b]);
  out_.push_back(kInvalid);
  const int g = num_halfedges();  // g: m->b, g^1: b->m
  const int k = g + 2;            // k: m->c, k^1: c->m
  const int j = g + 4;            // j: m->d, j^1: d->m
  to_.insert(to_.end(), {b, m, c, m, d, m});
  next_.resize(to_.size());
  prev_.resize(to_.size());
  face_.resize(to_.size());
  const int f2 = num_faces(), f3 = f2 + 1;
  face_halfedge_.push_back(g);
  face_halfedge_.push_back(g ^ 1);
  original_face_.push_back(original_face_[f0]);
  original_face_.push_back(original_face_[f1]);

  auto link = [&](int x, int y, int z, int f) {
    next_[x] = y; next_[y] = z; next_[z] = x;
    prev_[y] = x; prev_[z] = y; prev_[x] = z;
    face_[x] = face_[y] = face_[z] = f;
  };
  to_[h] = m;  // h: a->m; o keeps pointing at a and now leaves m
  link(h, k, hp, f0);           // (a, m, c)
  link(g, hn, k ^ 1, f2);       // (m, b, c)
  link(o, on, j ^ 1, f1);       // (m, a, d)
  link(g ^ 1, j, op, f3);       // (b, m, d)
  face_halfedge_[f0] = h;
  face_halfedge_[f1] = o;
  out_[m] = g;
  if (out_[b] == o) out_[b] = g ^ 1;
  return m;
}

void RefinableMesh::undo_split() {
  assert(!splits_.empty());
  const SplitRecord r = splits_.back();
  splits_.pop_back();
  const int h = 2 * r.edge, o = h + 1;
  const int k = next_[h], hp = next_[k];
  const int g = next_[k ^ 1];  // f2 = (g, hn, k^1)
  const int hn = next_[g];
  const int on = next_[o];
  const int op = prev_[g ^ 1];  // f3 = (g^1, j, op)
  const int b = to_[g];
  const int f0 = face_[h], f1 = face_[o];
  to_[h] = b;
  next_[h] = hn; next_[hn] = hp; next_[hp] = h;
  prev_[hn] = h; prev_[hp] = hn; prev_[h] = hp;
  face_[hn] = f0;
  next_[o] = on; next_[on] = op; next_[op] = o;
  prev_[on] = o; prev_[op] = on; prev_[o] = op;
  face_[op] = f1;
  out_[b] = r.b_out;
  face_halfedge_[f0] = r.f0_halfedge;
  face_halfedge_[f1] = r.f1_halfedge;
  pos_.pop_back();
  out_.pop_back();
  to_.resize(to_.size() - 6);
  next_.resize(to_.size());
  prev_.resize(to_.size());
  face_.resize(to_.size());
  face_halfedge_.resize(face_halfedge_.size() - 2);
  original_face_.resize(face_halfedge_.size());
}

}  // namespace embed
