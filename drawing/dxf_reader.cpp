// DXF reading: dxflib's callbacks collect the entities of model space and of each block in file units; the
// expansion then walks model space, places each block through its INSERT (nested, rotated, scaled, mirrored,
// arrayed), skips hidden layers and flattens every curve within the tolerance in world millimetres.
#include "dxf_reader.h"

#include "dxf_geometry.h"
#include "dxf_groups.h"

#include <dxflib/dl_creationadapter.h>
#include <dxflib/dl_dxf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace vepro::drawing {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxNesting = 64;
constexpr std::size_t kMaxArray = 100000;  // copies of one arrayed INSERT

enum class Kind { line, arc, circle, ellipse, polyline, spline, insert };

const char* name_of(Kind k) {
  switch (k) {
    case Kind::line: return "LINE";
    case Kind::arc: return "ARC";
    case Kind::circle: return "CIRCLE";
    case Kind::ellipse: return "ELLIPSE";
    case Kind::polyline: return "POLYLINE";
    case Kind::spline: return "SPLINE";
    case Kind::insert: return "INSERT";
  }
  return "";
}

// One entity as the file gives it, in its block's units (and, for ARC, CIRCLE, polylines and INSERT, in its
// object coordinate system: mirrored in x when the extrusion points down).
struct Entity {
  Kind kind = Kind::line;
  std::string layer;
  int handle = -1;
  bool flipped = false;  // extrusion (0,0,-1): OCS x runs along world -x
  Vec2 a, b;             // LINE ends; ARC/CIRCLE/ELLIPSE centre in a; ELLIPSE major axis end (relative) in b
  double radius = 0, angle1 = 0, angle2 = 0, ratio = 1;
  std::vector<Vec2> vertices;  // polyline
  std::vector<double> bulges;
  bool closed = false;
  bool skip_3d = false;  // a 3D polyline or mesh
  dxf::Nurbs spline;
  std::size_t fit_points = 0;
  std::string block;  // INSERT
  double sx = 1, sy = 1, rotation = 0, col_spacing = 0, row_spacing = 0;
  int cols = 1, rows = 1;
};

struct Block {
  Vec2 base;
  std::vector<Entity> entities;
};

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string hex(int handle) {
  if (handle < 0) return {};
  char text[16];
  std::snprintf(text, sizeof text, "%X", static_cast<unsigned>(handle));
  return text;
}

// dxflib's callbacks. Vertices, knots and control points belong to the entity added last.
class Collector : public DL_CreationAdapter {
 public:
  std::map<std::string, Block> blocks;  // by upper-case name (DXF names are case-insensitive)
  Block model;
  std::map<std::string, std::string> hidden_layers;  // upper-case name -> "frozen" or "off"
  int insunits = -1;
  std::map<std::string, std::size_t> skipped;  // entity kind -> count (no outline)
  std::size_t paper_space = 0, not_planar = 0;

  void addLayer(const DL_LayerData& d) override {
    // Off is a negative colour (62) in the layer table; dxflib hands the layer record's colour over as attributes.
    if (d.flags & 1) hidden_layers[upper(d.name)] = "frozen";
    else if (d.off || getAttributes().getColor() < 0) hidden_layers[upper(d.name)] = "off";
  }
  void addBlock(const DL_BlockData& d) override {
    current_ = &blocks[upper(d.name)];
    current_->base = {d.bpx, d.bpy};
  }
  void endBlock() override { current_ = &model; }
  void setVariableInt(const std::string& key, int value, int) override {
    if (key == "$INSUNITS") insunits = value;
  }

  void addLine(const DL_LineData& d) override {
    if (Entity* e = add(Kind::line, false)) e->a = {d.x1, d.y1}, e->b = {d.x2, d.y2};
  }
  void addArc(const DL_ArcData& d) override {
    if (Entity* e = add(Kind::arc, true)) e->a = {d.cx, d.cy}, e->radius = d.radius, e->angle1 = d.angle1, e->angle2 = d.angle2;
  }
  void addCircle(const DL_CircleData& d) override {
    if (Entity* e = add(Kind::circle, true)) e->a = {d.cx, d.cy}, e->radius = d.radius;
  }
  void addEllipse(const DL_EllipseData& d) override {
    if (Entity* e = add(Kind::ellipse, false)) {
      e->a = {d.cx, d.cy}, e->b = {d.mx, d.my}, e->ratio = d.ratio, e->angle1 = d.angle1, e->angle2 = d.angle2;
      e->flipped = extrusion_z() < 0;  // the minor axis is extrusion x major
    }
  }
  void addPolyline(const DL_PolylineData& d) override {
    if (Entity* e = add(Kind::polyline, true)) {
      e->closed = (d.flags & 1) != 0;
      e->skip_3d = (d.flags & (8 | 16 | 64)) != 0;
    }
  }
  void addVertex(const DL_VertexData& d) override {
    if (Entity* e = last(Kind::polyline)) e->vertices.push_back({d.x, d.y}), e->bulges.push_back(d.bulge);
  }
  void addSpline(const DL_SplineData& d) override {
    if (Entity* e = add(Kind::spline, false)) {
      e->spline.degree = d.degree;
      e->closed = (d.flags & 1) != 0;
    }
  }
  void addKnot(const DL_KnotData& d) override {
    if (Entity* e = last(Kind::spline)) e->spline.knots.push_back(d.k);
  }
  void addControlPoint(const DL_ControlPointData& d) override {
    if (Entity* e = last(Kind::spline)) e->spline.points.push_back({d.x, d.y}), e->spline.weights.push_back(d.w);
  }
  void addFitPoint(const DL_FitPointData&) override {
    if (Entity* e = last(Kind::spline)) ++e->fit_points;
  }
  void addInsert(const DL_InsertData& d) override {
    if (Entity* e = add(Kind::insert, true)) {
      e->block = d.name, e->a = {d.ipx, d.ipy}, e->sx = d.sx, e->sy = d.sy, e->rotation = d.angle;
      e->cols = d.cols, e->rows = d.rows, e->col_spacing = d.colSp, e->row_spacing = d.rowSp;
    }
  }

  // What is no outline to cut: counted and reported once per kind.
  void addPoint(const DL_PointData&) override { skip("POINT"); }
  void addXLine(const DL_XLineData&) override { skip("XLINE"); }
  void addRay(const DL_RayData&) override { skip("RAY"); }
  void addTrace(const DL_TraceData&) override { skip("TRACE"); }
  void add3dFace(const DL_3dFaceData&) override { skip("3DFACE"); }
  void addSolid(const DL_SolidData&) override { skip("SOLID"); }
  void addMText(const DL_MTextData&) override { skip("MTEXT"); }
  void addText(const DL_TextData&) override { skip("TEXT"); }
  void addArcAlignedText(const DL_ArcAlignedTextData&) override { skip("ARCALIGNEDTEXT"); }
  void addDimAlign(const DL_DimensionData&, const DL_DimAlignedData&) override { skip("DIMENSION"); }
  void addDimLinear(const DL_DimensionData&, const DL_DimLinearData&) override { skip("DIMENSION"); }
  void addDimRadial(const DL_DimensionData&, const DL_DimRadialData&) override { skip("DIMENSION"); }
  void addDimDiametric(const DL_DimensionData&, const DL_DimDiametricData&) override { skip("DIMENSION"); }
  void addDimAngular(const DL_DimensionData&, const DL_DimAngular2LData&) override { skip("DIMENSION"); }
  void addDimAngular3P(const DL_DimensionData&, const DL_DimAngular3PData&) override { skip("DIMENSION"); }
  void addDimOrdinate(const DL_DimensionData&, const DL_DimOrdinateData&) override { skip("DIMENSION"); }
  void addLeader(const DL_LeaderData&) override { skip("LEADER"); }
  void addHatch(const DL_HatchData&) override { skip("HATCH"); }
  void addImage(const DL_ImageData&) override { skip("IMAGE"); }

 private:
  double extrusion_z() {
    const double* dir = getExtrusion()->getDirection();
    return dir[2];
  }

  // A new entity in the current block, or nullptr (counted) when it lies in paper space or, for an entity
  // drawn in its object coordinate system, its plane is not the XY plane.
  Entity* add(Kind kind, bool ocs) {
    const DL_Attributes attributes = getAttributes();
    last_ = nullptr;
    if (attributes.isInPaperSpace()) {
      ++paper_space;
      return nullptr;
    }
    const double* dir = getExtrusion()->getDirection();
    if (ocs && (std::fabs(dir[0]) > 1e-9 || std::fabs(dir[1]) > 1e-9)) {
      ++not_planar;
      return nullptr;
    }
    Entity e;
    e.kind = kind;
    e.layer = attributes.getLayer();
    e.handle = attributes.getHandle();
    e.flipped = ocs && dir[2] < 0;
    current_->entities.push_back(std::move(e));
    last_ = &current_->entities.back();
    return last_;
  }
  Entity* last(Kind kind) { return last_ && last_->kind == kind ? last_ : nullptr; }
  void skip(const std::string& kind) {
    last_ = nullptr;
    ++skipped[kind];
  }

  Block* current_ = &model;
  Entity* last_ = nullptr;
};

// Line of each handle's entity (the "0" group two lines before its "5" group), found when first asked for.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  SourcePosition of(int handle) {
    if (handle < 0) return {};
    if (!indexed_) index();
    const auto it = lines_.find(handle);
    return it == lines_.end() ? SourcePosition{} : SourcePosition{it->second, 1};
  }

 private:
  static std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
  }
  void index() {
    indexed_ = true;
    std::size_t line = 1, at = 0;
    std::string_view previous_code;
    while (at < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', at), text_.size());
      const std::string_view code = trim(text_.substr(at, end - at));
      const std::size_t value_at = end + 1;
      if (value_at > text_.size()) break;
      const std::size_t value_end = std::min(text_.find('\n', value_at), text_.size());
      if (code == "5") {
        const std::string value(trim(text_.substr(value_at, value_end - value_at)));
        char* stop = nullptr;
        const unsigned long h = std::strtoul(value.c_str(), &stop, 16);
        if (stop != value.c_str()) lines_.emplace(static_cast<int>(h), line > 2 ? line - 2 : line);
      }
      previous_code = code;
      line += 2;
      at = value_end + 1;
    }
  }
  std::string_view text_;
  bool indexed_ = false;
  std::map<int, std::size_t> lines_;
};

// $INSUNITS: millimetres per drawing unit and the unit's name; 0 for a unit no part is drawn in.
double mm_per(int insunits, std::string& name) {
  struct Unit {
    int code;
    double mm;
    const char* name;
  };
  static const Unit units[] = {{1, 25.4, "inches"},         {2, 304.8, "feet"},        {4, 1, "millimetres"},
                               {5, 10, "centimetres"},      {6, 1000, "metres"},       {8, 25.4e-6, "microinches"},
                               {9, 0.0254, "mils"},         {10, 914.4, "yards"},      {13, 0.001, "micrometres"},
                               {14, 100, "decimetres"}};
  for (const Unit& u : units)
    if (u.code == insunits) {
      name = u.name;
      return u.mm;
    }
  return 0;
}

// An angle span brought into (0, full] (a zero span, or one a rounding away from a whole turn, is the whole turn);
// not finite when the span is not.
double sweep_of(double span, double full) {
  double sweep = std::fmod(span, full);
  if (sweep <= 0) sweep += full;
  if (sweep < full * 1e-10 || sweep > full * (1 - 1e-10)) sweep = full;
  return std::isfinite(span) ? sweep : span;
}

Affine rotation(double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  return {c, s, -s, c, 0, 0};
}
Affine translation(Vec2 v) { return {1, 0, 0, 1, v.x, v.y}; }
Affine scaling(double sx, double sy) { return {sx, 0, 0, sy, 0, 0}; }
const Affine kFlipX{-1, 0, 0, 1, 0, 0};

// Walks the entities from model space down through the INSERTs and flattens them in world millimetres.
class Expander {
 public:
  Expander(const Collector& collected, Lines& lines, const DxfReadOptions& options, DxfDrawing& out)
      : c_(collected), lines_(lines), options_(options), out_(out) {}

  void expand(const Block& block, const std::string& block_name, const Affine& to_world, const std::string& insert_layer) {
    for (const Entity& e : block.entities) {
      // Layer 0 inside a block takes the layer of the INSERT that places it.
      const std::string layer = upper(e.layer) == "0" && !insert_layer.empty() ? insert_layer : e.layer;
      if (const auto hidden = c_.hidden_layers.find(upper(layer)); hidden != c_.hidden_layers.end()) {
        ++hidden_[layer + "\" is " + hidden->second];
        continue;
      }
      const Affine placed = e.flipped && e.kind != Kind::ellipse ? to_world * kFlipX : to_world;
      const double stretch = std::max(placed.max_stretch(), 1e-300);
      const double tolerance = options_.tolerance_mm / stretch;
      DxfSource source{name_of(e.kind), hex(e.handle), e.layer, block_name, lines_.of(e.handle)};
      if (e.kind == Kind::insert) {
        insert(e, placed, layer, source);
        continue;
      }
      DxfPiece piece;
      piece.source = std::move(source);
      switch (e.kind) {
        case Kind::line: piece.line = {e.a, e.b}; break;
        case Kind::circle:
          piece.line = dxf::arc_points(e.a, e.radius, 0, 2 * kPi, tolerance);
          piece.line.pop_back();
          piece.closed = true;
          break;
        case Kind::arc: {
          const double sweep = sweep_of(e.angle2 - e.angle1, 360);  // degrees, counter-clockwise from angle1 to angle2
          if (!std::isfinite(sweep) || !std::isfinite(e.angle1)) fail(piece.source, "angles that are no finite number of turns");
          piece.line = dxf::arc_points(e.a, e.radius, e.angle1 * kPi / 180, sweep * kPi / 180, tolerance);
          break;
        }
        case Kind::ellipse: ellipse(e, piece, tolerance); break;
        case Kind::polyline:
          if (!polyline(e, piece, tolerance)) continue;
          break;
        case Kind::spline: spline(e, piece, tolerance); break;
        case Kind::insert: break;
      }
      if (!valid(e, piece)) continue;
      for (Vec2& p : piece.line) p = placed(p);
      count(piece);
      out_.pieces.push_back(std::move(piece));
    }
  }

  void report() const {
    if (!options_.warn) return;
    for (const auto& [what, n] : hidden_)
      options_.warn({out_.root, std::to_string(n) + " entit" + (n == 1 ? "y" : "ies") + " skipped: layer \"" + what});
  }

 private:
  [[noreturn]] static void fail(const DxfSource& s, const std::string& why) { throw SvgError(s.where, s.describe() + ": " + why); }

  void count(const DxfPiece& piece) {
    points_ += piece.line.size();
    if (points_ > options_.max_points)
      fail(piece.source, "the drawing flattens to more than " + std::to_string(options_.max_points) +
                             " points at this resolution: import it smaller or with a coarser --cpm");
  }

  bool valid(const Entity& e, const DxfPiece& piece) {
    for (Vec2 p : piece.line)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::fabs(p.x) > 1e12 || std::fabs(p.y) > 1e12)
        fail(piece.source, "a coordinate that is not a finite number of reasonable size");
    if ((e.kind == Kind::arc || e.kind == Kind::circle) && !(e.radius > 0)) {
      warn(piece.source, "radius " + std::to_string(e.radius) + " is not positive: skipped");
      return false;
    }
    return piece.line.size() >= 2;
  }

  void warn(const DxfSource& s, const std::string& message) const {
    if (options_.warn) options_.warn({s.where, s.describe() + ": " + message});
  }

  void ellipse(const Entity& e, DxfPiece& piece, double tolerance) {
    const Vec2 major = e.b;
    const double side = e.flipped ? -1 : 1;  // minor axis = extrusion x major
    const Vec2 minor{-side * e.ratio * major.y, side * e.ratio * major.x};
    const double sweep = sweep_of(e.angle2 - e.angle1, 2 * kPi);
    if (!std::isfinite(sweep) || !std::isfinite(e.angle1)) fail(piece.source, "parameters that are no finite number of turns");
    const double t0 = e.angle1, t1 = t0 + sweep;
    piece.closed = sweep == 2 * kPi;
    if (!(std::hypot(major.x, major.y) > 0) || !(e.ratio > 0) || !(e.ratio <= 1 + 1e-9))
      fail(piece.source, "a major axis of zero length or an axis ratio outside (0, 1]");
    piece.line = dxf::ellipse_points(e.a, major, minor, t0, t1, tolerance);
    if (piece.closed) piece.line.pop_back();
  }

  bool polyline(const Entity& e, DxfPiece& piece, double tolerance) {
    if (e.skip_3d) {
      warn(piece.source, "a 3D polyline or mesh is no 2D outline: skipped");
      return false;
    }
    if (e.vertices.empty()) return false;
    piece.line = {e.vertices.front()};
    const std::size_t n = e.vertices.size();
    for (std::size_t i = 1; i < n; ++i) dxf::append_bulge(piece.line, e.vertices[i], e.bulges[i - 1], tolerance);
    if (e.closed && n > 1) {
      dxf::append_bulge(piece.line, e.vertices.front(), e.bulges[n - 1], tolerance);
      piece.line.pop_back();  // a closed piece does not repeat its first point
      piece.closed = true;
    }
    return true;
  }

  void spline(const Entity& e, DxfPiece& piece, double tolerance) {
    if (e.spline.points.empty())
      fail(piece.source, e.fit_points > 0 ? "gives only fit points, no control points and knots (export the spline with its control points)"
                                          : "has no control points");
    if (const std::string problem = dxf::nurbs_problem(e.spline); !problem.empty()) fail(piece.source, problem);
    try {
      piece.line = dxf::nurbs_points(e.spline, tolerance, options_.max_points);
    } catch (const std::length_error& why) {
      fail(piece.source, why.what());
    }
    const Vec2 first = piece.line.front(), last = piece.line.back();
    if (e.closed && std::hypot(first.x - last.x, first.y - last.y) <= tolerance) {
      piece.line.pop_back();
      piece.closed = true;
    }
  }

  void insert(const Entity& e, const Affine& placed, const std::string& layer, const DxfSource& source) {
    const auto found = c_.blocks.find(upper(e.block));
    if (found == c_.blocks.end()) fail(source, "inserts block \"" + e.block + "\", which the file does not define");
    if (std::find(stack_.begin(), stack_.end(), found->first) != stack_.end())
      fail(source, "inserts block \"" + e.block + "\" inside itself");
    if (stack_.size() >= kMaxNesting) fail(source, "blocks nest deeper than " + std::to_string(kMaxNesting));
    if (!(std::isfinite(e.sx) && std::isfinite(e.sy) && e.sx != 0 && e.sy != 0)) {
      warn(source, "a scale of zero flattens block \"" + e.block + "\" to nothing: skipped");
      return;
    }
    const std::size_t cols = static_cast<std::size_t>(std::max(1, e.cols)), rows = static_cast<std::size_t>(std::max(1, e.rows));
    if (cols * rows > kMaxArray) fail(source, "an array of more than " + std::to_string(kMaxArray) + " copies");
    const Block& block = found->second;
    stack_.push_back(found->first);
    // world = placed . T(insertion) . R(angle) . T(array cell) . S(sx, sy) . T(-base)
    const Affine local = scaling(e.sx, e.sy) * translation(-1.0 * block.base);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < cols; ++c) {
        const Vec2 cell{static_cast<double>(c) * e.col_spacing, static_cast<double>(r) * e.row_spacing};
        expand(block, e.block, placed * translation(e.a) * rotation(e.rotation * kPi / 180) * translation(cell) * local, layer);
      }
    stack_.pop_back();
  }

  const Collector& c_;
  Lines& lines_;
  const DxfReadOptions& options_;
  DxfDrawing& out_;
  std::vector<std::string> stack_;
  std::map<std::string, std::size_t> hidden_;
  std::size_t points_ = 0;
};

}  // namespace

std::string DxfSource::describe() const {
  std::string s = entity;
  if (!handle.empty()) s += " " + handle;
  s += " on layer \"" + layer + "\"";
  if (!block.empty()) s += " (in block \"" + block + "\")";
  return s;
}

DxfDrawing read_dxf(std::string_view text, const DxfReadOptions& options) {
  DxfDrawing out;
  check_dxf_groups(text);  // dxflib reads a bad number as 0 and trusts the counts it allocates by
  Collector collected;
  {
    std::istringstream in{std::string(text)};
    DL_Dxf reader;
    bool ok = false;
    try {
      ok = reader.in(in, &collected);
    } catch (const std::exception& e) {
      throw SvgError(out.root, std::string("DXF: dxflib cannot read the file: ") + e.what());
    }
    if (!ok) throw SvgError(out.root, "DXF: dxflib cannot read the file as ASCII DXF");
  }
  const auto warn = [&](const std::string& message) {
    if (options.warn) options.warn({out.root, message});
  };
  std::string unit;
  if (collected.insunits <= 0) {
    warn("the drawing gives no units ($INSUNITS " + std::string(collected.insunits < 0 ? "missing" : "0, unitless") +
         "): read as millimetres");
    out.mm_per_unit = 1;
  } else if (!(out.mm_per_unit = mm_per(collected.insunits, unit))) {
    throw SvgError(out.root, "DXF: $INSUNITS " + std::to_string(collected.insunits) +
                                 " is no unit a part is drawn in (inches, feet, mm, cm, m, mils, micrometres ... are read)");
  }
  Lines lines(text);
  Expander expander(collected, lines, options, out);
  expander.expand(collected.model, "", scaling(out.mm_per_unit, out.mm_per_unit), "");
  expander.report();
  for (const auto& [kind, n] : collected.skipped)
    warn(std::to_string(n) + " " + kind + " entit" + (n == 1 ? "y" : "ies") + " skipped: no outline to cut");
  if (collected.paper_space > 0) warn(std::to_string(collected.paper_space) + " paper-space entities skipped (model space is read)");
  if (collected.not_planar > 0)
    warn(std::to_string(collected.not_planar) + " entities skipped: drawn in a plane other than XY (extrusion not along Z)");
  return out;
}

}  // namespace vepro::drawing
