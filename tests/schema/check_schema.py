#!/usr/bin/env python3
"""Checks schema/scenario.schema.json against the scenario files the project ships and tests.

  check_schema.py [SOURCE_DIR]        (default: the repository this script is in)

1. The schema itself is a valid JSON Schema draft 2020-12 (Draft202012Validator.check_schema).
2. Every scenario that iapf_sim accepts validates: scenarios/*.yaml, tests/cli/scenarios/*.yaml
   and the fuzz seeds in fuzz/corpus/scenario_loader/*.yaml without an '# expect:' line; also
   with draft-07 rules, which editors based on yaml-language-server apply to any schema.
3. Every fixture in tests/cli/invalid/*.yaml is classified below, in exactly one of
     REJECTED       invalid for a reason the schema expresses (type, range, unknown key, enum,
                    required key): the schema must reject it, with an error at or around a key
                    path that the fixture's '# expect:' lines name;
     BEYOND_SCHEMA  invalid for a reason no JSON Schema can express (sizes against the number of
                    UAVs, comparisons between keys, graph structure, geometry, NaN, overrides):
                    the schema must accept it, which shows it is not stricter than documented;
     NOT_YAML       rejected before any schema applies: a YAML syntax error or a duplicate key,
                    which this script's YAML reading must report.
   A new fixture fails the check until it is added to one of them. Invalid fuzz seeds (with an
   '# expect:' line) are checked the same way when they carry a classified fixture's name.

YAML is read the way iapf_sim's loader (src/cli/yaml_reader.cpp) reads it, not with PyYAML's
YAML 1.1 rules: plain scalars are numbers only in the loader's grammar (YAML 1.2 core floats and
decimal ints, .inf/-.inf/+.inf, .nan; not 0x10, 0o7, 1_000, 1:30; 010 is ten), booleans and nulls
are YAML 1.2 core (so yes/no/on/off stay strings, which the schema accepts where a boolean
belongs, like the loader), '<<' is an ordinary key (no merge keys), timestamps stay strings,
duplicate keys are errors, and a finite literal too large for a double (1e400) is a string (the
loader refuses it as a number too).

Exit status: 0 all checks passed; 1 a check failed (each failure names the file, its line and
the key path, as $.a.b[2]); 77 python3-jsonschema (>= 4, draft 2020-12) or python3-yaml is
missing (ctest: SKIP_RETURN_CODE 77).
"""

import json
import math
import os
import re
import sys

try:
    import yaml
    import jsonschema
    from jsonschema import Draft202012Validator
except ImportError as e:  # pragma: no cover - depends on the machine
    sys.stderr.write("check_schema: cannot import %s: install the Debian packages python3-yaml and "
                     "python3-jsonschema (scripts/install-deps.sh)\n" % e.name)
    sys.exit(77)

# ---- the classification of tests/cli/invalid/*.yaml --------------------------------------------

REJECTED = {
    "coordinates_too_far.yaml": "maximum: a coordinate beyond +-1e7 (the coordinate window)",
    "gain_overflows.yaml": "maximum: a gain above 1e9 (the magnitude window)",
    "length_unit_subnormal.yaml": "minimum: a length unit below 1e-9 (the magnitude window)",
    "max_speed_huge.yaml": "maximum: a speed above 1e9 (the magnitude window)",
    "unsupported_tag.yaml": "type: a !!binary value decodes to bytes, which no key takes",
    "algorithm_not_a_scalar.yaml": "enum: a list where an algorithm name belongs",
    "bad_algorithm.yaml": "enum: 'iapf_consensu' is no algorithm",
    "bool_expected.yaml": "type: 'maybe' is neither a boolean nor yes/no/on/off",
    "communication_bad_values.yaml": "range and type: delay < 0, burst_length in (0, 1), seed 1.5, noise and lag < 0",
    "communication_loss_one.yaml": "range: communication.loss must be < 1",
    "cylinder_without_height.yaml": "required: a cylinder needs height (if type is cylinder)",
    "cylinder_zero_height.yaml": "range: height must be > 0",
    "dt_negative.yaml": "range: time.dt must be > 0",
    "dt_zero.yaml": "range: time.dt must be > 0",
    "edges_and_adjacency.yaml": "graph.adjacency and graph.edges together (not: required both)",
    "edges_bad_link.yaml": "array size: a link has 2 to 4 items",
    "edges_empty.yaml": "array size: two UAVs need at least one link",
    "edges_expected_distance_matrix.yaml": "type: with graph.edges, expected_distance is a number",
    "edges_id_zero.yaml": "range: UAV ids start at 1",
    "edges_non_integer_id.yaml": "type: a UAV id is an integer",
    "edges_nonpositive_weight.yaml": "range: a link's weight must be > 0",
    "edges_not_a_list.yaml": "type: graph.edges is a list",
    "edges_zero_expected_distance.yaml": "range: a link's d_uij must be > 0",
    "empty_file.yaml": "required: an empty document has no uavs",
    "empty_uavs.yaml": "type: 'uavs:' with nothing under it is no list of at least one UAV",
    "exponent_cap_too_large.yaml": "range: exponent_cap must be in (0, 60]",
    "gamma_negative.yaml": "range: gamma3 must be > 0",
    "gamma_zero.yaml": "range: gamma2 must be > 0",
    "hemisphere_with_height.yaml": "only a cylinder has a height (if type is not cylinder)",
    "hemisphere_zero_radius.yaml": "range: radius must be > 0",
    "inf_max_speed.yaml": "range: .inf where a finite number is needed (maximum: largest double)",
    "inf_target.yaml": "range: -.inf in a vector (minimum: -largest double)",
    "many_errors.yaml": "type and unknown key: '1 minute', 'fast', gamma_2",
    "map_instead_of_number.yaml": "type: a map where a number belongs",
    "max_speed_zero.yaml": "range: max_speed must be > 0",
    "message_timeout_zero.yaml": "range: message_timeout must be > 0",
    "metrics_bad_thresholds.yaml": "range: formation_tolerance > 0, encounter_distance >= 0",
    "metrics_unknown_key.yaml": "unknown key formation_tolerence",
    "missing_adjacency.yaml": "required: two UAVs need graph.adjacency or graph.edges",
    "missing_position.yaml": "required: a UAV needs a position",
    "missing_target.yaml": "required: a UAV needs a target without formation.target",
    "missing_uavs.yaml": "required: uavs",
    "motion_key_typo.yaml": "unknown key sped, required speed",
    "motion_not_a_map.yaml": "type: motion is a map",
    "moving_speed_zero.yaml": "range: motion.speed must be > 0",
    "moving_without_speed.yaml": "required: motion.speed",
    "negative_adjacency_weight.yaml": "range: adjacency weights must be >= 0",
    "negative_radius.yaml": "range: radius must be > 0",
    "negative_record_interval.yaml": "range: record_interval must be >= 0",
    "negative_sensing_range.yaml": "range: uav_range must be >= 0",
    "negative_unlinked_weight.yaml": "range: unlinked.weight must be >= 0",
    "negative_velocity_damping.yaml": "range: velocity_damping must be >= 0",
    "not_a_map.yaml": "type: the document is a list, not a map",
    "number_expected.yaml": "type: 'fast' where a number belongs",
    "obstacle_missing_radius.yaml": "required: an obstacle needs a radius",
    "overflow_number.yaml": "type: 1e400 overflows a double (read as a string, like the loader)",
    "q_out_of_range.yaml": "range: q must be in (0, 1)",
    "q_zero.yaml": "range: q must be in (0, 1)",
    "quoted_number.yaml": "type: a quoted \"10\" is a string",
    "uav_key_typo.yaml": "unknown key positon, required position",
    "uavs_not_a_list.yaml": "type: uavs is a list",
    "unknown_key_typo.yaml": "unknown key d_mn",
    "unknown_obstacle_type.yaml": "enum: 'spere' is no shape",
    "unknown_top_level_key.yaml": "unknown key obstacle",
    "vector_expected.yaml": "array size: a vector has 3 numbers",
}

BEYOND_SCHEMA = {
    "override_creates_unknown.yaml": "valid as a file: the error comes from its --set argument",
    "adjacency_wrong_size.yaml": "a row's length against the number of UAVs",
    "asymmetric_adjacency.yaml": "a_ij = a_ji across entries",
    "communication_bursts_too_short.yaml": "burst_length >= loss / (1 - loss): a relation of two keys",
    "d_max_below_d_min.yaml": "repulsive.d_max > repulsive.d_min: a comparison of two keys",
    "duration_below_dt.yaml": "time.duration >= time.dt: a comparison of two keys",
    "edges_duplicate.yaml": "a link listed twice (uniqueness up to order)",
    "edges_no_spanning_tree.yaml": "graph structure (assumption 3)",
    "edges_self_loop.yaml": "i != j within a link",
    "edges_unknown_uav.yaml": "a UAV id against the number of UAVs",
    "expected_distance_wrong_size.yaml": "matrix size against the number of UAVs",
    "geometry_errors_together.yaml": "start geometry: inside an obstacle, UAVs too close",
    "inter_uav_d_min_equals_d_max.yaml": "inter_uav.d_max > inter_uav.d_min: two keys",
    "nan_position.yaml": "NaN: every comparison with NaN is false, so no keyword rejects it",
    "no_spanning_tree.yaml": "graph structure (assumption 3)",
    "nonzero_diagonal.yaml": "a_ii = 0: an entry's position in the matrix",
    "override_out_of_range.yaml": "valid as a file; the --set override in '# args:' breaks it",
    "starts_inside_obstacle.yaml": "start geometry",
    "target_inside_obstacle.yaml": "target geometry against d_omin and arrival_tolerance",
    "tunnelling_override.yaml": "valid as a file; the --set override in '# args:' breaks it",
    "tunnelling_time_step.yaml": "max_speed * dt < repulsive.d_min: a product of two keys",
    "uavs_too_close.yaml": "start geometry against safety.uav_separation",
    "underflow_number.yaml": "1e-400 underflows a double: the schema sees 0, which record_interval allows",
    "zero_expected_distance.yaml": "d_uij from the offsets of two UAVs: a relation between items",
}

NOT_YAML = {
    "duplicate_key.yaml": "a duplicate key (JSON Schema sees a map with each key once)",
    "duplicate_nested_key.yaml": "a duplicate key inside a list item",
    "name_not_utf8.yaml": ("a byte that is not UTF-8 (Latin-1): YAML text is Unicode, so this "
                           "script refuses it while decoding, the loader names the key"),
    "syntax_error.yaml": "YAML syntax error: an unclosed flow sequence",
    "tab_indentation.yaml": "YAML syntax error: tabs as indentation",
    "top_level_comma.yaml": "YAML syntax error: a line starting with ','",
    "unclosed_quote.yaml": ("an unterminated quoted string; yaml-cpp 0.7 reads it to the end of the "
                            "file (then uavs is missing), PyYAML reports it"),
}

# ---- YAML as the loader reads it --------------------------------------------------------------

NUMBER = re.compile(r"^[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?$")
INTEGER = re.compile(r"^[-+]?[0-9]+$")
INFINITY = re.compile(r"^[-+]?\.(?:inf|Inf|INF)$")
NAN = re.compile(r"^\.(?:nan|NaN|NAN)$")
DBL_MAX = sys.float_info.max


class YamlProblem(Exception):
    def __init__(self, line, column, message):
        super().__init__(message)
        self.line, self.column, self.message = line, column, message


class ScenarioLoader(yaml.SafeLoader):
    """SafeLoader with the loader's scalar rules, no merge keys, duplicate keys as errors."""


ScenarioLoader.yaml_implicit_resolvers = {}
ScenarioLoader.add_implicit_resolver(
    "tag:yaml.org,2002:null", re.compile(r"^(?:~|null|Null|NULL|)$"), ["~", "n", "N", ""])
ScenarioLoader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF"))
ScenarioLoader.add_implicit_resolver("tag:yaml.org,2002:int", INTEGER, list("-+0123456789"))
ScenarioLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile("|".join(p.pattern for p in (NUMBER, INFINITY, NAN))), list("-+.0123456789"))


def construct_number(loader, node):
    text = loader.construct_scalar(node)
    if INFINITY.match(text):
        return -math.inf if text.startswith("-") else math.inf
    if NAN.match(text):
        return math.nan
    if not NUMBER.match(text):
        return text  # e.g. !!float 1_000: the loader does not read it as a number
    if INTEGER.match(text):
        value = int(text, 10)  # 010 is ten, as in YAML 1.2 and the loader
        return value if abs(value) <= DBL_MAX else text
    value = float(text)
    return value if math.isfinite(value) else text  # 1e400: "too large for a double"


def construct_mapping(loader, node, deep=False):
    if not isinstance(node, yaml.MappingNode):
        raise YamlProblem(node.start_mark.line + 1, node.start_mark.column + 1, "expected a map")
    out, first = {}, {}
    for key_node, value_node in node.value:
        if isinstance(key_node, yaml.ScalarNode):
            key = key_node.value  # the key's text, as yaml-cpp's Scalar() gives it
        else:  # the loader: "keys must be plain names"; the schema rejects this name
            key = "<a %s as key at line %d>" % (key_node.id, key_node.start_mark.line + 1)
        line = key_node.start_mark.line + 1
        if key in out:
            raise YamlProblem(line, key_node.start_mark.column + 1,
                              "duplicate key '%s' (first given at line %d)" % (key, first[key]))
        first[key] = line
        out[key] = loader.construct_object(value_node, deep=deep)
    return out


ScenarioLoader.add_constructor("tag:yaml.org,2002:int", construct_number)
ScenarioLoader.add_constructor("tag:yaml.org,2002:float", construct_number)
ScenarioLoader.construct_mapping = construct_mapping


def read_yaml(path):
    """(node, data) of the file's single document; raises YamlProblem."""
    with open(path, "rb") as f:
        text = f.read().decode("utf-8")
    loader = ScenarioLoader(text)
    try:
        node = loader.get_single_node()
        data = loader.construct_document(node) if node is not None else None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
        line, column = (mark.line + 1, mark.column + 1) if mark else (0, 0)
        what = " ".join(x for x in (getattr(e, "context", None), getattr(e, "problem", None)) if x)
        raise YamlProblem(line, column, "YAML: %s" % (what or str(e)).replace("\n", " "))
    finally:
        loader.dispose()
    return node, data


# ---- paths and locations ----------------------------------------------------------------------

def key_path(parts):
    """['uavs', 0, 'position'] -> 'uavs[0].position' (the loader's key paths)."""
    out = ""
    for p in parts:
        out += "[%d]" % p if isinstance(p, int) else (p if not out else "." + p)
    return out


def json_path(parts):
    return "$" + "".join("[%d]" % p if isinstance(p, int) else "." + str(p) for p in parts)


def locate(node, parts):
    """(line, column) of the deepest node along parts."""
    best = node.start_mark if node is not None else None
    for p in parts:
        nxt = None
        if isinstance(node, yaml.MappingNode) and isinstance(p, str):
            for k, v in node.value:
                if isinstance(k, yaml.ScalarNode) and k.value == p:
                    nxt = k if v.start_mark.line > k.start_mark.line or (
                        isinstance(v, yaml.ScalarNode) and v.value == "") else v
                    node = v
                    break
        elif isinstance(node, yaml.SequenceNode) and isinstance(p, int) and p < len(node.value):
            node = node.value[p]
            nxt = node
        if nxt is None:
            break
        best = nxt.start_mark
    return (best.line + 1, best.column + 1) if best is not None else (1, 1)


def precise_parts(error):
    """The key path an error is about: for 'required' the missing key, for additionalProperties
    the unknown key, for {"not": {"required": [a, b]}} the second of the two keys."""
    parts = list(error.absolute_path)
    inst = error.instance
    if error.validator == "required" and isinstance(inst, dict):
        missing = [k for k in error.validator_value if k not in inst]
        if missing:
            return parts + [missing[0]]
    if error.validator == "not" and isinstance(inst, dict) and \
            isinstance(error.validator_value, dict) and "required" in error.validator_value:
        return parts + [error.validator_value["required"][-1]]  # the loader blames the last one
    if error.validator == "additionalProperties" and isinstance(inst, dict):
        known = set(error.schema.get("properties", {}))
        extra = [k for k in inst if k not in known]
        if extra:
            return parts + [extra[0]]
    return parts


def at_or_under(path, base):
    if not base:
        return True
    if not path.startswith(base):
        return False
    return len(path) == len(base) or path[len(base)] in ".["


def related(a, b):
    return at_or_under(a, b) or at_or_under(b, a)


def leaf_errors(error):
    """The most specific errors under an anyOf/oneOf (their context), else the error itself."""
    if not error.context:
        return [error]
    best = jsonschema.exceptions.best_match(error.context)
    return leaf_errors(best) if best is not None else [error]


def message(error):
    if error.validator == "not" and error.validator_value == {}:  # {"not": {}}: a forbidden key
        why = error.schema.get("description", "") if isinstance(error.schema, dict) else ""
        return "%r: this key is not allowed here%s" % (error.instance, " (%s)" % why if why else "")
    if error.validator == "not" and isinstance(error.validator_value, dict) and \
            "required" in error.validator_value:  # {"not": {"required": [a, b]}}: not a and b
        return "%s must not be given together" % " and ".join(
            repr(k) for k in error.validator_value["required"])
    return error.message


def describe(rel, node, error):
    parts = precise_parts(error)
    line, column = locate(node, parts)
    detail = ""
    leaves = leaf_errors(error)
    if leaves != [error]:
        detail = " (e.g. %s: %s)" % (json_path(precise_parts(leaves[0])), message(leaves[0]))
    return "%s:%d:%d: %s: %s%s" % (rel, line, column, json_path(parts), message(error), detail)


# ---- fixture expectations ---------------------------------------------------------------------

PATH_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*|\[[0-9]+\])*$")


def expected_paths(text):
    """Key paths named by the '# expect:' lines ('PATH: message')."""
    out = []
    for line in text.splitlines():
        m = re.match(r"^#\s*expect:\s*(.*)$", line)
        if not m:
            continue
        body = m.group(1)
        if body.startswith("--set "):  # "--set K=V: error: PATH: message"
            body = body.split(": error: ", 1)[-1]
        if body.startswith("error: "):
            body = body[len("error: "):]
        head = body.split(": ", 1)[0]
        out.append(head if PATH_RE.match(head) else "")
    return out


def has_expect(text):
    return re.search(r"^#\s*expect:", text, re.M) is not None


# ---- the checks -------------------------------------------------------------------------------

def main(argv):
    root = os.path.abspath(argv[1] if len(argv) > 1 else
                           os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    failures = []
    passed = 0

    def fail(msg):
        failures.append(msg)

    def rel(p):
        return os.path.relpath(p, root)

    def listing(sub):
        d = os.path.join(root, sub)
        return sorted(os.path.join(d, f) for f in os.listdir(d) if f.endswith(".yaml")) \
            if os.path.isdir(d) else []

    schema_file = os.path.join(root, "schema", "scenario.schema.json")
    try:
        with open(schema_file, encoding="utf-8") as f:
            schema = json.load(f)
    except (OSError, ValueError) as e:
        print("check_schema: FAIL %s: cannot read it as JSON: %s" % (rel(schema_file), e))
        return 1
    try:
        Draft202012Validator.check_schema(schema)
    except jsonschema.exceptions.SchemaError as e:
        msg = getattr(e, "message", None) or str(e)
        where = json_path(list(getattr(e, "absolute_path", []) or []))
        print("check_schema: FAIL %s: %s: not a valid draft 2020-12 schema: %s"
              % (rel(schema_file), where, msg))
        return 1
    validator = Draft202012Validator(schema)
    # yaml-language-server (VS Code's YAML extension) evaluates any schema with draft-07 rules
    # (prefixItems, for one, is ignored there). The schema is written so that those rules are at
    # most more lenient: whatever the loader accepts must not be flagged in an editor either.
    draft7 = jsonschema.Draft7Validator(schema)

    def errors_of(path, accepted=False):
        """('yaml', problem) or ('schema', node, [errors]). accepted: the loader accepts the
        file as far as a schema can tell, so draft-07 rules must not reject it either."""
        try:
            node, data = read_yaml(path)
        except YamlProblem as p:
            return ("yaml", p)
        except (OSError, UnicodeDecodeError) as e:
            return ("yaml", YamlProblem(0, 0, str(e)))
        errs = sorted(validator.iter_errors(data), key=lambda e: list(map(str, e.absolute_path)))
        if accepted and not errs:
            for e in draft7.iter_errors(data):
                e.message = "with draft-07 rules (as yaml-language-server reads the schema): " + \
                    e.message
                errs.append(e)
        return ("schema", node, errs)

    # 2. valid scenarios
    valid = listing("scenarios") + listing(os.path.join("tests", "cli", "scenarios"))
    corpus = listing(os.path.join("fuzz", "corpus", "scenario_loader"))
    corpus_invalid = []
    for p in corpus:
        with open(p, encoding="utf-8", errors="replace") as f:
            (corpus_invalid if has_expect(f.read()) else valid).append(p)
    if not listing("scenarios"):
        fail("%s: no scenarios/*.yaml found (wrong SOURCE_DIR?)" % root)
    for p in valid:
        r = errors_of(p, accepted=True)
        if r[0] == "yaml":
            fail("%s:%d:%d: cannot be read: %s" % (rel(p), r[1].line, r[1].column, r[1].message))
        elif r[2]:
            for e in r[2]:
                fail(describe(rel(p), r[1], e))
        else:
            passed += 1

    # 3. invalid fixtures
    lists = {"REJECTED": REJECTED, "BEYOND_SCHEMA": BEYOND_SCHEMA, "NOT_YAML": NOT_YAML}
    for a in lists:
        for b in lists:
            if a < b:
                for name in sorted(set(lists[a]) & set(lists[b])):
                    fail("check_schema.py: %s is in both %s and %s" % (name, a, b))
    fixtures = listing(os.path.join("tests", "cli", "invalid"))
    names = {os.path.basename(p) for p in fixtures}
    for lname, entries in lists.items():
        for name in sorted(set(entries) - names):
            fail("check_schema.py: %s lists %s, which is not in tests/cli/invalid" % (lname, name))
    for p in fixtures + corpus_invalid:
        name = os.path.basename(p)
        with open(p, encoding="utf-8", errors="replace") as f:
            text = f.read()
        in_corpus = p in corpus_invalid
        if name in REJECTED:
            r = errors_of(p)
            if r[0] == "yaml":
                fail("%s:%d:%d: expected the schema to reject it (%s), but it is not readable "
                     "YAML: %s" % (rel(p), r[1].line, r[1].column, REJECTED[name], r[1].message))
                continue
            node, errs = r[1], r[2]
            if not errs:
                fail("%s: $: the schema accepts it, but it is invalid for a reason the schema "
                     "expresses (%s)" % (rel(p), REJECTED[name]))
                continue
            wanted = expected_paths(text)
            got = [key_path(precise_parts(leaf)) for e in errs for leaf in [e] + leaf_errors(e)]
            if wanted and not any(related(g, w) for g in got for w in wanted):
                fail("%s: the schema rejects it, but not at the key path its '# expect:' lines "
                     "name (%s); schema errors: %s"
                     % (rel(p), ", ".join(w or "$" for w in wanted),
                        "; ".join(describe(rel(p), node, e) for e in errs)))
                continue
            passed += 1
        elif name in BEYOND_SCHEMA:
            r = errors_of(p, accepted=True)
            if r[0] == "yaml":
                fail("%s:%d:%d: listed in BEYOND_SCHEMA but not readable YAML: %s"
                     % (rel(p), r[1].line, r[1].column, r[1].message))
            elif r[2]:
                fail("%s: listed in BEYOND_SCHEMA (%s), so the schema must accept it, but: %s"
                     % (rel(p), BEYOND_SCHEMA[name],
                        "; ".join(describe(rel(p), r[1], e) for e in r[2])))
            else:
                passed += 1
        elif name in NOT_YAML:
            r = errors_of(p)
            if r[0] != "yaml":
                fail("%s: listed in NOT_YAML (%s), but it reads as YAML%s"
                     % (rel(p), NOT_YAML[name], "" if not r[2] else
                        " (and the schema rejects it: %s)" % describe(rel(p), r[1], r[2][0])))
            else:
                passed += 1
        elif in_corpus:
            continue  # an invalid fuzz seed with no fixture of its name: nothing to compare with
        else:
            fail("%s: unclassified fixture: add it to REJECTED, BEYOND_SCHEMA or NOT_YAML in "
                 "tests/schema/check_schema.py" % rel(p))

    if failures:
        for f in failures:
            print("check_schema: FAIL " + f)
        print("check_schema: %d failure(s), %d file check(s) passed" % (len(failures), passed))
        return 1
    print("check_schema: ok: schema valid (draft 2020-12); %d valid scenario(s) validate; "
          "%d invalid fixture(s) classified (%d rejected by the schema, %d beyond it, %d not YAML)"
          % (len(valid), len(fixtures), len(REJECTED), len(BEYOND_SCHEMA), len(NOT_YAML)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
