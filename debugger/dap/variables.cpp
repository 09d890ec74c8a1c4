// DAP scopes and variables (registers, flags, curves, PLC, setpoints), setVariable and data breakpoints.
#include "debugger/dap/arguments.h"
#include "debugger/views.h"
#include "isa/isa.h"
#include "peripherals/plc.h"

namespace vepro::debugger::dap {

namespace {

json variable(const std::string& name, const std::string& value, int reference = 0) {
  return {{"name", name}, {"value", value}, {"variablesReference", reference}};
}

int flag_index(const std::string& name) {
  for (size_t f = 0; f < std::size(isa::kFlagNames); ++f)
    if (isa::kFlagNames[f] == name) return static_cast<int>(f);
  throw RequestError("no flag '" + name + "' (EF LT ZF GT OF UF LI OE)");
}

}  // namespace

int Adapter::reference(Scope scope) {
  scopes_.push_back(scope);
  return static_cast<int>(scopes_.size());
}

json Adapter::scopes(const json& a) {
  const int k = kernel_of_frame(a);
  using K = Scope::Kind;
  json list = json::array();
  auto add = [&](const char* name, K kind, bool expensive) {
    list.push_back({{"name", name}, {"variablesReference", reference({kind, k, 0, 0})}, {"expensive", expensive}});
  };
  add("Registers", K::kRegisters, false);
  add("Flags", K::kFlags, false);
  add("Curves", K::kCurves, false);
  add("PLC", K::kPlc, false);
  add("Setpoints", K::kSetpoints, false);
  return {{"scopes", list}};
}

json Adapter::variables(const json& a) {
  const int ref = integer(a, "variablesReference", 0);
  if (ref < 1 || static_cast<size_t>(ref) > scopes_.size()) throw RequestError("variablesReference " + std::to_string(ref) + " is not current");
  const Scope scope = scopes_[static_cast<size_t>(ref - 1)];
  Session& s = session();
  json list = json::array();
  using K = Scope::Kind;
  switch (scope.kind) {
    case K::kRegisters: {
      json regs = regs_json(s, scope.kernel);  // R(0)..R(DIM), the named, the non-zero and the changed ones
      for (const json& r : regs["R"]) {
        const std::string name = r["name"].get<std::string>();
        json v = variable(name.empty() ? "R(" + std::to_string(r["index"].get<int>()) + ")" : name, std::to_string(r["value"].get<int32_t>()));
        v["evaluateName"] = v["name"];
        v["type"] = "R(" + std::to_string(r["index"].get<int>()) + ")";
        if (r["changed"].get<bool>()) v["presentationHint"] = {{"attributes", {"hasSideEffects"}}};
        list.push_back(v);
      }
      list.push_back(variable("S", hex(regs["S"].get<uint32_t>())));
      break;
    }
    case K::kFlags: {
      const periph::RegisterFile& regs = registers_of(s.machine(), scope.kernel);
      for (size_t f = 0; f < std::size(isa::kFlagNames); ++f) {
        json v = variable(std::string(isa::kFlagNames[f]), regs.flag(static_cast<periph::Flag>(f)) ? "1" : "0");
        v["evaluateName"] = v["name"];
        list.push_back(v);
      }
      break;
    }
    case K::kCurves: {
      const periph::RegisterFile& regs = registers_of(s.machine(), scope.kernel);
      for (int i = 0; i < regs.curve_count(); ++i) {
        if (regs.c(i).axes() == 0) continue;
        json v = variable("C(" + std::to_string(i) + ")", curve_summary(regs.c(i)), reference({K::kCurve, scope.kernel, i, 0}));
        v["evaluateName"] = v["name"];
        list.push_back(v);
      }
      break;
    }
    case K::kCurve: {
      const periph::Curve& c = registers_of(s.machine(), scope.kernel).c(scope.curve);
      for (int axis = 1; axis <= periph::kMaxAxis; ++axis) {
        if (!c.has_axis(axis)) continue;
        json v = variable(periph::axis_name(axis), std::to_string(c.length()) + " points",
                          reference({K::kAxis, scope.kernel, scope.curve, axis}));
        v["indexedVariables"] = c.length();
        list.push_back(v);
      }
      break;
    }
    case K::kAxis: {
      const periph::Curve& c = registers_of(s.machine(), scope.kernel).c(scope.curve);
      if (!c.has_axis(scope.axis)) break;  // the curve changed shape since
      const size_t start = static_cast<size_t>(std::max(0, integer(a, "start", 0)));
      const int count = integer(a, "count", 0);
      const size_t end = count > 0 ? std::min(c.length(), start + static_cast<size_t>(count)) : c.length();
      for (size_t i = start; i < end; ++i) {
        json v = variable("[" + std::to_string(i) + "]", std::to_string(c.at(scope.axis, i)));
        v["evaluateName"] = "C(" + std::to_string(scope.curve) + "." + std::to_string(scope.axis) + ")[" + std::to_string(i) + "]";
        list.push_back(v);
      }
      break;
    }
    case K::kPlc: {
      periph::PlcState p = s.machine().plc().state();
      list.push_back(variable("P", hex(s.machine().plc().word())));
      list.push_back(variable("spindle_rpm", std::to_string(p.spindle_rpm)));
      list.push_back(variable("clockwise", p.clockwise ? "true" : "false"));
      list.push_back(variable("coolant", p.coolant ? "true" : "false"));
      list.push_back(variable("tool", std::to_string(p.tool)));
      list.push_back(variable("text", periph::describe_plc(p)));
      break;
    }
    case K::kSetpoints: {
      const periph::SetpointBlock& out = s.output();
      list.push_back(variable("count", std::to_string(out.size())));
      for (size_t i = out.size() > 10 ? out.size() - 10 : 0; i < out.size(); ++i) {
        std::string text;
        std::span<const int32_t> row = out.row(i);
        for (size_t j = 0; j < row.size(); ++j) {
          if (j) text += ' ';
          text += periph::axis_name(static_cast<int>(j) + 1);
          text += '=';
          text += std::to_string(row[j]);
        }
        if (out.rapid(i)) text += " rapid";
        list.push_back(variable("#" + std::to_string(i), text));
      }
      break;
    }
  }
  return {{"variables", list}};
}

json Adapter::set_variable(const json& a) {
  const int ref = integer(a, "variablesReference", 0);
  if (ref < 1 || static_cast<size_t>(ref) > scopes_.size()) throw RequestError("variablesReference " + std::to_string(ref) + " is not current");
  const Scope scope = scopes_[static_cast<size_t>(ref - 1)];
  const std::string name = string(a, "name", "");
  const int64_t value = Expression::parse(string(a, "value", ""), session().symbols()).evaluate(session().context(scope.kernel));
  if (scope.kind == Scope::Kind::kRegisters) {
    if (value < INT32_MIN || value > INT32_MAX) throw RequestError(std::to_string(value) + " does not fit a register");
    session().set_register(scope.kernel, session().symbols().register_index(name), static_cast<int32_t>(value));
  } else if (scope.kind == Scope::Kind::kFlags) {
    if (value != 0 && value != 1) throw RequestError("a flag is 0 or 1");
    session().set_flag(scope.kernel, static_cast<periph::Flag>(flag_index(name)), value != 0);
  } else {
    throw RequestError("only registers and flags can be set here (the debug console's `set` does memory)");
  }
  return {{"value", std::to_string(value)}};
}

// A data breakpoint is a session watch: dataId "k:SPEC", SPEC a register, flag, @ADDR or C(i) read in kernel k.
json Adapter::data_breakpoint_info(const json& a) {
  const std::string name = string(a, "name", "");
  int k = session().kernel();
  if (const int ref = integer(a, "variablesReference", 0); ref > 0) {
    if (static_cast<size_t>(ref) > scopes_.size()) throw RequestError("variablesReference " + std::to_string(ref) + " is not current");
    const Scope& scope = scopes_[static_cast<size_t>(ref - 1)];
    using K = Scope::Kind;
    if (scope.kind != K::kRegisters && scope.kind != K::kFlags && scope.kind != K::kCurves)
      return {{"dataId", nullptr}, {"description", name + " cannot be watched"}};
    k = scope.kernel;
  }
  if (!parse_curve_name(name)) {
    try {
      Expression::parse(name, session().symbols());
    } catch (const std::invalid_argument& e) {
      return {{"dataId", nullptr}, {"description", e.what()}};
    }
  }
  return {{"dataId", std::to_string(k) + ":" + name}, {"description", name + " in kernel " + std::to_string(k)},
          {"accessTypes", {"write"}}, {"canPersist", false}};
}

json Adapter::set_data_breakpoints(const json& a) {
  const json& list = member_array(a, "breakpoints");
  for (size_t i = 0; i < list.size(); ++i) needs(list[i], "breakpoints", i, "dataId"), string(list[i], "dataId", "");  // before any is changed
  for (int id : watches_) session().remove(id);
  watches_.clear();
  json result = json::array();
  for (const json& b : list) {
    const std::string id = string(b, "dataId", "");
    const size_t colon = id.find(':');
    try {
      if (colon == std::string::npos || colon == 0 || id.find_first_not_of("0123456789") < colon)
        throw RequestError("dataId '" + id.substr(0, 80) + "' is not one dataBreakpointInfo gave");
      const int k = std::stoi(id.substr(0, colon));
      if (k >= session().machine().kernel_count()) throw RequestError("kernel " + std::to_string(k) + " does not exist");
      const std::string spec = id.substr(colon + 1);
      std::optional<CurveName> curve = parse_curve_name(spec);
      const Watch& w = curve ? session().add_watch(k, *curve, spec)
                             : session().add_watch(k, Expression::parse(spec, session().symbols()), spec);
      watches_.push_back(w.id);
      result.push_back({{"id", w.id}, {"verified", true}, {"description", spec + " = " + w.value}});
    } catch (const std::exception& e) {
      result.push_back({{"verified", false}, {"message", e.what()}});
    }
  }
  return {{"breakpoints", result}};
}

}  // namespace vepro::debugger::dap
