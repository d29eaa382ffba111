//! The `.msg` files of `usv_msgs` (msgs/msg) and our copies of the standard
//! ones (msgs/std) against the build files and the Rust code, without Python:
//!
//! - `CMakeLists.txt` lists exactly the files in msgs/msg (and the packages
//!   they use are build dependencies in CMakeLists.txt and package.xml);
//! - every file is a type of `usv_msgs::usv::all_types()` whose `DEFINITION`
//!   is that file, and every such type has its file (std copies likewise);
//! - every field is documented: a comment on its line, or a comment line (or a
//!   commented constant) above it in the same paragraph;
//! - every float field of usv_msgs ends with a unit suffix, or is in
//!   [`FLOAT_NAME_ALLOWED`] with a reason;
//! - the constants of each `.msg` equal the Rust associated consts (names,
//!   types and values, both ways);
//! - each Rust struct has the `.msg` fields in the same order with the mapped
//!   types (`float64`→`f64`, `T[]`→`Vec<T>`, ...; the table in src/lib.rs);
//! - `dependencies()` names exactly the types each `.msg` nests.
//!
//! Known gaps in the `.msg` files that are reported to the lead but not yet
//! fixed are listed in [`KNOWN_UNDOCUMENTED`]; an entry that is no longer
//! needed fails the test, so the list only shrinks.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use usv_msgs::RosMessage;
use usv_msgs::TypeInfo;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use usv_msgs::sensor_msgs::{NavSatFix, NavSatStatus};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::*;

const PACKAGE: &str = "usv_msgs";

/// Unit suffixes a float field name of usv_msgs must end with.
const UNIT_SUFFIXES: &[&str] = &["_rad", "_radps", "_mps", "_m", "_s", "_m2"];

/// Float fields of usv_msgs without a unit suffix: (type, field, reason).
const FLOAT_NAME_ALLOWED: &[(&str, &str, &str)] = &[
    (
        "CgState",
        "position_covariance",
        "same name, layout and unit (m^2, ENU, row-major) as sensor_msgs/NavSatFix.position_covariance, \
         so tools and readers can treat both alike; the unit is in the comment",
    ),
    ("ShoreHeartbeat", "loss_ratio", "a fraction of heartbeats (0..1): dimensionless"),
    ("LinkPeer", "loss_ratio", "a fraction of heartbeats (0..1): dimensionless"),
    ("AlertCondition", "value", "its unit depends on the alert kind, as Alert.value"),
    ("AlertCondition", "limit", "its unit depends on the alert kind, as Alert.limit"),
    ("Alert", "value", "its unit depends on the alert kind (m, rad or s), as the comment says"),
    ("Alert", "limit", "its unit depends on the alert kind (m, rad or s), as the comment says"),
    (
        "CurrentEstimate",
        "current_covariance",
        "a covariance of velocities: its unit m^2/s^2 has no suffix of the list; it is in the comment",
    ),
];

/// Fields of msgs/msg without any comment, reported to the lead:
/// (file stem, field). Remove an entry once the `.msg` documents the field.
const KNOWN_UNDOCUMENTED: &[(&str, &str)] = &[];

// ---------------------------------------------------------------------------
// .msg parsing

#[derive(Debug, Clone, PartialEq, Eq)]
enum ArrayKind {
    None,
    Fixed(usize),
    Unbounded,
    Bounded(usize),
}

#[derive(Debug, Clone, PartialEq, Eq)]
struct MsgType {
    /// `float64`, `string`, `std_msgs/Header`, `HullPoint`, ...
    base: String,
    string_bound: Option<usize>,
    array: ArrayKind,
}

const BASE_TYPES: &[&str] = &[
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
    "uint64", "string", "wstring",
];

impl MsgType {
    fn parse(text: &str) -> Result<MsgType, String> {
        let (head, array) = match text.find('[') {
            None => (text, ArrayKind::None),
            Some(i) => {
                let inner = text[i + 1..].strip_suffix(']').ok_or(format!("bad array type {text:?}"))?;
                let array = if inner.is_empty() {
                    ArrayKind::Unbounded
                } else if let Some(n) = inner.strip_prefix("<=") {
                    ArrayKind::Bounded(n.parse().map_err(|_| format!("bad bound in {text:?}"))?)
                } else {
                    ArrayKind::Fixed(inner.parse().map_err(|_| format!("bad size in {text:?}"))?)
                };
                (&text[..i], array)
            }
        };
        let (base, string_bound) = match head.split_once("<=") {
            Some((b, n)) => (b, Some(n.parse().map_err(|_| format!("bad string bound in {text:?}"))?)),
            None => (head, None),
        };
        let ok_name = |s: &str| {
            !s.is_empty()
                && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                && !s.starts_with(|c: char| c.is_ascii_digit())
        };
        let valid = BASE_TYPES.contains(&base)
            || match base.split_once('/') {
                Some((pkg, name)) => {
                    ok_name(pkg) && ok_name(name) && name.starts_with(|c: char| c.is_ascii_uppercase())
                }
                None => ok_name(base) && base.starts_with(|c: char| c.is_ascii_uppercase()),
            };
        if !valid {
            return Err(format!("unknown type {text:?}"));
        }
        if string_bound.is_some() && !matches!(base, "string" | "wstring") {
            return Err(format!("bound on a non-string type {text:?}"));
        }
        Ok(MsgType { base: base.to_owned(), string_bound, array })
    }

    fn is_base(&self) -> bool {
        BASE_TYPES.contains(&self.base.as_str())
    }

    /// `pkg/Name` of a nested type, resolved against the package of the file.
    fn nested(&self, own_package: &str) -> Option<String> {
        if self.is_base() {
            return None;
        }
        Some(match self.base.split_once('/') {
            Some((pkg, name)) => format!("{pkg}/{name}"),
            None => format!("{own_package}/{}", self.base),
        })
    }

    /// The Rust type the crate maps this to (the table in msgs/src/lib.rs).
    fn rust_type(&self) -> Result<String, String> {
        if self.string_bound.is_some() {
            return Err("bounded strings have no mapping in usv-msgs".into());
        }
        let elem = match self.base.as_str() {
            "bool" => "bool".to_owned(),
            "byte" | "char" | "uint8" => "u8".to_owned(),
            "int8" => "i8".to_owned(),
            "uint16" => "u16".to_owned(),
            "int16" => "i16".to_owned(),
            "uint32" => "u32".to_owned(),
            "int32" => "i32".to_owned(),
            "uint64" => "u64".to_owned(),
            "int64" => "i64".to_owned(),
            "float32" => "f32".to_owned(),
            "float64" => "f64".to_owned(),
            "string" => "String".to_owned(),
            "wstring" => return Err("wstring has no mapping in usv-msgs".into()),
            nested => nested.rsplit('/').next().unwrap().to_owned(),
        };
        Ok(match self.array {
            ArrayKind::None => elem,
            ArrayKind::Fixed(n) => format!("[{elem};{n}]"),
            ArrayKind::Unbounded => format!("Vec<{elem}>"),
            ArrayKind::Bounded(_) => return Err("bounded sequences have no mapping in usv-msgs".into()),
        })
    }
}

#[derive(Debug, Clone)]
struct Field {
    line: usize,
    typ: MsgType,
    type_text: String,
    name: String,
    comment: Option<String>,
}

#[derive(Debug, Clone)]
struct Constant {
    line: usize,
    typ: String,
    name: String,
    value: String,
    comment: Option<String>,
}

#[derive(Debug, Clone)]
enum Line {
    Blank,
    Comment,
    Constant(Constant),
    Field(Field),
}

#[derive(Debug)]
struct MsgFile {
    path: PathBuf,
    package: String,
    name: String,
    text: String,
    lines: Vec<Line>,
}

impl MsgFile {
    fn fields(&self) -> impl Iterator<Item = &Field> {
        self.lines.iter().filter_map(|l| if let Line::Field(f) = l { Some(f) } else { None })
    }

    fn constants(&self) -> impl Iterator<Item = &Constant> {
        self.lines.iter().filter_map(|l| if let Line::Constant(c) = l { Some(c) } else { None })
    }

    fn ros_name(&self) -> String {
        format!("{}/msg/{}", self.package, self.name)
    }

    /// Nested types, each once, in order of first appearance.
    fn nested_types(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for f in self.fields() {
            if let Some(n) = f.typ.nested(&self.package)
                && !out.contains(&n)
            {
                out.push(n);
            }
        }
        out
    }
}

/// Splits `code # comment`, ignoring `#` inside quotes (string constants).
fn split_comment(line: &str) -> (&str, Option<&str>) {
    let mut quote: Option<char> = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '#') => return (&line[..i], Some(line[i + 1..].trim())),
            _ => {}
        }
    }
    (line, None)
}

fn parse_msg(path: &Path, package: &str) -> MsgFile {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let lineno = i + 1;
        let here = format!("{}:{lineno}", path.display());
        let (code, comment) = split_comment(raw);
        let code = code.trim();
        if code.is_empty() {
            lines.push(if comment.is_some() { Line::Comment } else { Line::Blank });
            continue;
        }
        let (type_text, rest) =
            code.split_once(char::is_whitespace).unwrap_or_else(|| panic!("{here}: no name after type: {raw:?}"));
        let rest = rest.trim();
        let comment = comment.map(str::to_owned).filter(|c| !c.is_empty());
        if let Some((name, value)) = rest.split_once('=') {
            let name = name.trim();
            assert!(
                name.starts_with(|c: char| c.is_ascii_uppercase())
                    && name.chars().all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_'),
                "{here}: constant name {name:?} is not UPPER_SNAKE"
            );
            assert!(BASE_TYPES.contains(&type_text), "{here}: constant of non-primitive type {type_text:?}");
            lines.push(Line::Constant(Constant {
                line: lineno,
                typ: type_text.to_owned(),
                name: name.to_owned(),
                value: value.trim().to_owned(),
                comment,
            }));
        } else {
            let name = rest.split_whitespace().next().unwrap();
            assert!(
                name.starts_with(|c: char| c.is_ascii_lowercase())
                    && name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
                    && !name.contains("__")
                    && !name.ends_with('_'),
                "{here}: field name {name:?} is not lower_snake"
            );
            let typ = MsgType::parse(type_text).unwrap_or_else(|e| panic!("{here}: {e}"));
            lines.push(Line::Field(Field {
                line: lineno,
                typ,
                type_text: type_text.to_owned(),
                name: name.to_owned(),
                comment,
            }));
        }
    }
    MsgFile {
        path: path.to_owned(),
        package: package.to_owned(),
        name: path.file_stem().unwrap().to_str().unwrap().to_owned(),
        text,
        lines,
    }
}

fn msgs_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn files_in(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    out.sort();
    out
}

/// msgs/msg/*.msg, parsed.
fn usv_files() -> Vec<MsgFile> {
    files_in(&msgs_dir().join("msg"), "msg").iter().map(|p| parse_msg(p, PACKAGE)).collect()
}

/// msgs/std/<pkg>/msg/*.msg, parsed.
fn std_files() -> Vec<MsgFile> {
    let mut out = Vec::new();
    let std = msgs_dir().join("std");
    let mut pkgs: Vec<PathBuf> =
        std::fs::read_dir(&std).unwrap().map(|e| e.unwrap().path()).filter(|p| p.is_dir()).collect();
    pkgs.sort();
    for pkg in pkgs {
        let name = pkg.file_name().unwrap().to_str().unwrap().to_owned();
        for p in files_in(&pkg.join("msg"), "msg") {
            out.push(parse_msg(&p, &name));
        }
    }
    out
}

/// The standard types the crate defines.
fn std_types() -> Vec<TypeInfo> {
    vec![
        Time::type_info(),
        Header::type_info(),
        NavSatStatus::type_info(),
        NavSatFix::type_info(),
        KeyValue::type_info(),
        DiagnosticStatus::type_info(),
        DiagnosticArray::type_info(),
        usv_msgs::rosgraph_msgs::Clock::type_info(),
    ]
}

fn all_files() -> Vec<MsgFile> {
    let mut v = usv_files();
    v.extend(std_files());
    v
}

fn report(what: &str, problems: Vec<String>) {
    assert!(problems.is_empty(), "{what}:\n  {}", problems.join("\n  "));
}

// ---------------------------------------------------------------------------
// Build files

/// The quoted words inside `rosidl_generate_interfaces(...)` and the words after DEPENDENCIES.
fn cmake_interfaces() -> (Vec<String>, Vec<String>) {
    let text = std::fs::read_to_string(msgs_dir().join("CMakeLists.txt")).unwrap();
    let text: String = text.lines().map(|l| split_comment(l).0).collect::<Vec<_>>().join("\n");
    let start = text.find("rosidl_generate_interfaces(").expect("CMakeLists.txt has rosidl_generate_interfaces(");
    let body = &text[start + "rosidl_generate_interfaces(".len()..];
    let body = &body[..body.find(')').expect("closing parenthesis")];
    let mut files = Vec::new();
    let mut deps = Vec::new();
    let mut in_deps = false;
    for word in body.split_whitespace() {
        if word == "DEPENDENCIES" {
            in_deps = true;
        } else if word.starts_with(|c: char| c.is_ascii_uppercase()) && !word.starts_with('"') {
            in_deps = false; // another keyword (ADD_LINTER_TESTS, ...)
        } else if in_deps {
            deps.push(word.to_owned());
        } else if let Some(q) = word.strip_prefix('"').and_then(|w| w.strip_suffix('"')) {
            files.push(q.to_owned());
        }
    }
    (files, deps)
}

#[test]
fn cmake_lists_exactly_the_msg_files() {
    let (listed, deps) = cmake_interfaces();
    let mut problems = Vec::new();
    let mut seen = BTreeSet::new();
    for f in &listed {
        if !seen.insert(f) {
            problems.push(format!("CMakeLists.txt lists {f} twice"));
        }
        if !(f.starts_with("msg/") && f.ends_with(".msg")) {
            problems.push(format!("CMakeLists.txt lists {f}, not a msg/*.msg (no srv/action in this package)"));
        }
    }
    let on_disk: BTreeSet<String> = files_in(&msgs_dir().join("msg"), "msg")
        .iter()
        .map(|p| format!("msg/{}", p.file_name().unwrap().to_str().unwrap()))
        .collect();
    for f in on_disk.difference(&seen.iter().map(|s| s.to_string()).collect()) {
        problems.push(format!("{f} is not in CMakeLists.txt rosidl_generate_interfaces"));
    }
    for f in seen.iter().filter(|f| !on_disk.contains(**f)) {
        problems.push(format!("CMakeLists.txt lists {f}, which does not exist"));
    }

    // Package name and the dependencies the files need.
    let cmake = std::fs::read_to_string(msgs_dir().join("CMakeLists.txt")).unwrap();
    if !cmake.contains(&format!("project({PACKAGE})")) {
        problems.push(format!("CMakeLists.txt: project() is not {PACKAGE}"));
    }
    let package_xml = std::fs::read_to_string(msgs_dir().join("package.xml")).unwrap();
    if !package_xml.contains(&format!("<name>{PACKAGE}</name>")) {
        problems.push(format!("package.xml: <name> is not {PACKAGE}"));
    }
    let used: BTreeSet<String> = usv_files()
        .iter()
        .flat_map(|f| f.nested_types())
        .filter_map(|n| n.split_once('/').map(|(p, _)| p.to_owned()))
        .filter(|p| p != PACKAGE)
        .collect();
    for pkg in &used {
        if !deps.contains(pkg) {
            problems.push(format!("msgs/msg uses {pkg}, missing from DEPENDENCIES in CMakeLists.txt"));
        }
        if !cmake.contains(&format!("find_package({pkg} REQUIRED)")) {
            problems.push(format!("msgs/msg uses {pkg}, no find_package({pkg} REQUIRED) in CMakeLists.txt"));
        }
        if !package_xml.contains(&format!("<depend>{pkg}</depend>")) {
            problems.push(format!("msgs/msg uses {pkg}, no <depend>{pkg}</depend> in package.xml"));
        }
    }
    report("CMakeLists.txt / package.xml", problems);
}

// ---------------------------------------------------------------------------
// Files ↔ types

#[test]
fn every_msg_file_is_a_type_with_that_definition() {
    let mut problems = Vec::new();
    let check = |kind: &str, files: Vec<MsgFile>, types: Vec<TypeInfo>, problems: &mut Vec<String>| {
        let mut by_name: BTreeMap<String, TypeInfo> = BTreeMap::new();
        for t in types {
            if by_name.insert(t.ros_name(), t).is_some() {
                problems.push(format!("{kind}: {} twice", t.ros_name()));
            }
        }
        let mut files_seen = BTreeSet::new();
        for f in &files {
            files_seen.insert(f.ros_name());
            match by_name.get(&f.ros_name()) {
                None => problems.push(format!("{}: no Rust type {} ({kind})", f.path.display(), f.ros_name())),
                Some(t) if t.definition != f.text => problems.push(format!(
                    "{}: {}::DEFINITION is not this file's text (ros_message! names another file?)",
                    f.path.display(),
                    t.ros_name()
                )),
                Some(_) => {}
            }
        }
        for name in by_name.keys().filter(|n| !files_seen.contains(*n)) {
            problems.push(format!("{kind}: Rust type {name} has no .msg file"));
        }
    };
    let usv = usv_msgs::usv::all_types();
    for t in &usv {
        if t.package != PACKAGE {
            problems.push(format!("all_types() has {} of package {}", t.ros_name(), t.package));
        }
    }
    check("msgs/msg vs usv::all_types()", usv_files(), usv, &mut problems);
    check("msgs/std vs the standard types", std_files(), std_types(), &mut problems);
    report("files and types", problems);
}

#[test]
fn dependencies_are_the_nested_types() {
    let mut problems = Vec::new();
    let types: BTreeMap<String, TypeInfo> = usv_msgs::usv::all_types()
        .into_iter()
        .chain(std_types())
        .map(|t| (format!("{}/{}", t.package, t.name), t))
        .collect();
    for f in all_files() {
        let key = format!("{}/{}", f.package, f.name);
        let Some(t) = types.get(&key) else { continue }; // reported by every_msg_file_is_a_type...
        let nested: BTreeSet<String> = f.nested_types().into_iter().collect();
        let deps: Vec<String> = (t.dependencies)().iter().map(|d| format!("{}/{}", d.package, d.name)).collect();
        let dep_set: BTreeSet<String> = deps.iter().cloned().collect();
        if dep_set.len() != deps.len() {
            problems.push(format!("{key}: dependencies() names a type twice: {deps:?}"));
        }
        if dep_set != nested {
            problems.push(format!("{key}: dependencies() = {deps:?}, the .msg nests {nested:?}"));
        }
        for n in &nested {
            if !types.contains_key(n) {
                problems.push(format!("{}: nests {n}, which this crate does not define", f.path.display()));
            }
        }
    }
    report("dependencies()", problems);
}

// ---------------------------------------------------------------------------
// Documentation and names

/// A field is documented by a comment on its line, or by a comment line, or a
/// constant with a comment (an enumeration of its values), above it in the
/// same paragraph (no blank line between). Another field's trailing comment
/// does not count: it documents that field.
fn is_documented(lines: &[Line], index: usize) -> bool {
    if let Line::Field(f) = &lines[index]
        && f.comment.is_some()
    {
        return true;
    }
    for l in lines[..index].iter().rev() {
        match l {
            Line::Blank => return false,
            Line::Comment => return true,
            Line::Constant(c) if c.comment.is_some() => return true,
            Line::Constant(_) | Line::Field(_) => {}
        }
    }
    false
}

#[test]
fn every_field_is_documented() {
    let mut undocumented = Vec::new();
    for f in usv_files() {
        for (i, l) in f.lines.iter().enumerate() {
            if let Line::Field(field) = l
                && !is_documented(&f.lines, i)
            {
                undocumented.push((f.name.clone(), field.name.clone(), format!("{}:{}", f.path.display(), field.line)));
            }
        }
    }
    let mut problems = Vec::new();
    for (file, field, at) in &undocumented {
        if !KNOWN_UNDOCUMENTED.contains(&(file.as_str(), field.as_str())) {
            problems.push(format!("{at}: field {field} has no comment (unit, frame, sign or meaning)"));
        }
    }
    for (file, field) in KNOWN_UNDOCUMENTED {
        if !undocumented.iter().any(|(f, n, _)| f == file && n == field) {
            problems.push(format!("{file}.{field} is documented now (or gone): delete it from KNOWN_UNDOCUMENTED"));
        }
    }
    if !undocumented.is_empty() {
        println!(
            "known undocumented fields: {:?}",
            undocumented.iter().map(|(f, n, _)| format!("{f}.{n}")).collect::<Vec<_>>()
        );
    }
    report("documentation", problems);
}

#[test]
fn float_fields_have_a_unit_suffix() {
    let mut problems = Vec::new();
    let mut allowed_used = BTreeSet::new();
    for f in usv_files() {
        for field in f.fields() {
            if !matches!(field.typ.base.as_str(), "float64" | "float32") {
                continue;
            }
            if UNIT_SUFFIXES.iter().any(|s| field.name.ends_with(s)) {
                continue;
            }
            if let Some(a) = FLOAT_NAME_ALLOWED.iter().find(|(t, n, _)| *t == f.name && *n == field.name) {
                assert!(a.2.len() > 20, "FLOAT_NAME_ALLOWED {}.{}: give a reason", a.0, a.1);
                allowed_used.insert((a.0, a.1));
                continue;
            }
            problems.push(format!(
                "{}:{}: {} {} has no unit suffix ({})",
                f.path.display(),
                field.line,
                field.type_text,
                field.name,
                UNIT_SUFFIXES.join(", ")
            ));
        }
    }
    for (t, n, _) in FLOAT_NAME_ALLOWED {
        if !allowed_used.contains(&(*t, *n)) {
            problems
                .push(format!("FLOAT_NAME_ALLOWED names {t}.{n}, which is no float field without a suffix: delete it"));
        }
    }
    report("unit suffixes", problems);
}

// ---------------------------------------------------------------------------
// Constants
//
// The Rust side is a table written here by hand, but its values are the
// compiled associated consts themselves (`<NavSatStatus>::STATUS_UNKNOWN`), so
// type and value are what the compiler sees — parsing `-2` or `1 << 3` out of
// the source would be a second, weaker parser. To keep the hand table
// complete, a scan of msgs/src finds the *names* of the primitive `pub const`s
// in the `impl` blocks of message types, and the test requires the table to
// have exactly those; the .msg side must match the table both ways.

#[derive(Debug, Clone, PartialEq)]
enum Val {
    Int(i128),
    Float(f64),
    Bool(bool),
    Str(String),
}

trait ConstValue {
    const RUST: &'static str;
    fn val(&self) -> Val;
}

macro_rules! int_const {
    ($($t:ty),*) => {$(
        impl ConstValue for $t {
            const RUST: &'static str = stringify!($t);
            fn val(&self) -> Val { Val::Int(i128::from(*self)) }
        }
    )*};
}
int_const!(u8, i8, u16, i16, u32, i32, u64, i64);
impl ConstValue for f64 {
    const RUST: &'static str = "f64";
    fn val(&self) -> Val {
        Val::Float(*self)
    }
}
impl ConstValue for f32 {
    const RUST: &'static str = "f32";
    fn val(&self) -> Val {
        Val::Float(f64::from(*self))
    }
}
impl ConstValue for bool {
    const RUST: &'static str = "bool";
    fn val(&self) -> Val {
        Val::Bool(*self)
    }
}
impl ConstValue for &'static str {
    const RUST: &'static str = "&str";
    fn val(&self) -> Val {
        Val::Str((*self).to_owned())
    }
}

fn rust_type_of<T: ConstValue>(_: &T) -> &'static str {
    T::RUST
}

struct RustConst {
    /// `pkg/Name` of the message type.
    owner: String,
    rust_owner: &'static str,
    name: &'static str,
    rust_type: &'static str,
    value: Val,
}

macro_rules! rust_consts {
    ($($ty:ident => [$($name:ident),* $(,)?]),* $(,)?) => {
        vec![$($(RustConst {
            owner: format!("{}/{}", <$ty as RosMessage>::PACKAGE, <$ty as RosMessage>::NAME),
            rust_owner: stringify!($ty),
            name: stringify!($name),
            rust_type: rust_type_of(&<$ty>::$name),
            value: ConstValue::val(&<$ty>::$name),
        }),*),*]
    };
}

fn rust_constants() -> Vec<RustConst> {
    rust_consts![
        NmeaSentence => [DISPOSITION_DECODED, DISPOSITION_IGNORED, DISPOSITION_REJECTED, DISPOSITION_PENDING],
        GnssVelocity => [
            MODE_UNKNOWN, MODE_AUTONOMOUS, MODE_DIFFERENTIAL, MODE_ESTIMATED, MODE_RTK_FIXED, MODE_RTK_FLOAT,
            MODE_PRECISE, MODE_MANUAL, MODE_SIMULATOR,
        ],
        Heading => [REFERENCE_TRUE, REFERENCE_MAGNETIC, SOURCE_HDT, SOURCE_THS, SOURCE_HDG, SOURCE_HDM],
        WaterSpeed => [SOURCE_VHW, SOURCE_VBW],
        Wind => [REFERENCE_APPARENT, REFERENCE_THEORETICAL, REFERENCE_TRUE_NORTH],
        Depth => [SOURCE_DPT, SOURCE_DBT],
        NavSatStatus => [
            STATUS_UNKNOWN, STATUS_NO_FIX, STATUS_FIX, STATUS_SBAS_FIX, STATUS_GBAS_FIX,
            SERVICE_UNKNOWN, SERVICE_GPS, SERVICE_GLONASS, SERVICE_COMPASS, SERVICE_GALILEO,
        ],
        NavSatFix => [
            COVARIANCE_TYPE_UNKNOWN, COVARIANCE_TYPE_APPROXIMATED, COVARIANCE_TYPE_DIAGONAL_KNOWN, COVARIANCE_TYPE_KNOWN,
        ],
        DiagnosticStatus => [OK, WARN, ERROR, STALE],
        RouteWaypoint => [GEOMETRY_LOXODROME, GEOMETRY_ORTHODROME],
        Alert => [
            KIND_DEVIATION, KIND_CROSS_TRACK, KIND_COURSE_DIFFERENCE, KIND_TIME_LAG, KIND_EARLY_COURSE_CHANGE,
            KIND_WHEEL_OVER, KIND_END_OF_TRACK, KIND_POSITION_LOST, KIND_HEADING_LOST, KIND_LOG_LOST, KIND_STALE_PLAN, KIND_TRACK_CONTROL,
            KIND_DEAD_RECKONING, KIND_LINK_LOST, KIND_DANGEROUS_TARGET, KIND_LOST_TARGET,
            KIND_SHALLOW_WATER, KIND_DEPTH_TREND, KIND_POSITION_INTEGRITY, KIND_POSITION_DISAGREEMENT, KIND_SWEPT_PATH,
            KIND_PLAN_REFUSED,
            PRIORITY_CAUTION, PRIORITY_WARNING, PRIORITY_ALARM, STATE_ACTIVE_UNACKNOWLEDGED, STATE_ACTIVE_SILENCED,
            STATE_ACTIVE_ACKNOWLEDGED, STATE_RECTIFIED_UNACKNOWLEDGED, STATE_NORMAL,
        ],
        AlarmAck => [ACTION_ACKNOWLEDGE, ACTION_SILENCE],
        ControlCommand => [MODE_STOP, MODE_MANUAL, MODE_HEADING, MODE_TRACK],
        CommandAuthority => [ACTION_TAKE, ACTION_RELEASE, ACTION_HAND_OVER, ACTION_ACCEPT],
        CommandResult => [TOPIC_COMMAND, TOPIC_AUTHORITY, TOPIC_ALARM_ACK, TOPIC_ROUTE],
        VesselHeartbeat => [LINK_UP, LINK_LOST, MRC_CONTINUE_TO_WAYPOINT, MRC_HEADING_HOLD, MRC_STOP],
        ControlStatus => [
            MODE_STOP, MODE_MANUAL, MODE_HEADING, MODE_TRACK, POSITION_NONE, POSITION_GNSS, POSITION_DEAD_RECKONING,
        ],
        TrajectoryPoint => [KIND_LEG, KIND_WHEEL_OVER, KIND_ARC, KIND_END_OF_TURN, KIND_BRAKING_START, KIND_STOP],
        TrajectorySegment => [KIND_LEG, KIND_ARC],
        TrafficTarget => [CLASS_A, CLASS_B, COURSE_OVER_GROUND, COURSE_HEADING, COURSE_STATIONARY],
        TrafficPicture => [VELOCITY_NONE, VELOCITY_OVER_GROUND, VELOCITY_THROUGH_WATER],
    ]
}

/// The Rust type a ROS constant type maps to.
fn rust_const_type(ros: &str) -> Option<&'static str> {
    Some(match ros {
        "bool" => "bool",
        "byte" | "char" | "uint8" => "u8",
        "int8" => "i8",
        "uint16" => "u16",
        "int16" => "i16",
        "uint32" => "u32",
        "int32" => "i32",
        "uint64" => "u64",
        "int64" => "i64",
        "float32" => "f32",
        "float64" => "f64",
        "string" => "&str",
        _ => return None,
    })
}

fn parse_msg_value(typ: &str, text: &str) -> Result<Val, String> {
    match typ {
        "bool" => match text {
            "true" | "True" | "1" => Ok(Val::Bool(true)),
            "false" | "False" | "0" => Ok(Val::Bool(false)),
            _ => Err(format!("bad bool {text:?}")),
        },
        "float32" | "float64" => text.parse().map(Val::Float).map_err(|_| format!("bad float {text:?}")),
        "string" => {
            let unq = text
                .strip_prefix('"')
                .and_then(|t| t.strip_suffix('"'))
                .or_else(|| text.strip_prefix('\'').and_then(|t| t.strip_suffix('\'')))
                .unwrap_or(text);
            Ok(Val::Str(unq.to_owned()))
        }
        _ => {
            let v: i128 =
                if let Some(h) = text.strip_prefix("0x") { i128::from_str_radix(h, 16) } else { text.parse() }
                    .map_err(|_| format!("bad integer {text:?}"))?;
            Ok(Val::Int(v))
        }
    }
}

/// (Rust type ident, const name) of every primitive `pub const` in an
/// `impl Type {` block in msgs/src.
fn scanned_rust_constants() -> BTreeSet<(String, String)> {
    let mut out = BTreeSet::new();
    for path in files_in(&msgs_dir().join("src"), "rs") {
        let text = std::fs::read_to_string(&path).unwrap();
        let mut owner: Option<String> = None;
        for line in text.lines() {
            if let Some(rest) = line.strip_prefix("impl ") {
                // Only inherent impls of a plain type: `impl Name {`.
                owner = rest
                    .strip_suffix(" {")
                    .filter(|n| n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'))
                    .map(str::to_owned);
                continue;
            }
            if line == "}" {
                owner = None;
                continue;
            }
            let Some(owner) = &owner else { continue };
            let Some(decl) = line.trim().strip_prefix("pub const ") else { continue };
            let Some((name, rest)) = decl.split_once(':') else { continue };
            let ty = rest.split('=').next().unwrap().trim();
            if ["u8", "i8", "u16", "i16", "u32", "i32", "u64", "i64", "f32", "f64", "bool", "&str", "&'static str"]
                .contains(&ty)
            {
                out.insert((owner.clone(), name.trim().to_owned()));
            }
        }
    }
    out
}

#[test]
fn constants_equal_the_rust_consts() {
    let table = rust_constants();
    let mut problems = Vec::new();

    // The table covers every primitive const of the message types' impls.
    let tabled: BTreeSet<(String, String)> =
        table.iter().map(|c| (c.rust_owner.to_owned(), c.name.to_owned())).collect();
    let scanned = scanned_rust_constants();
    for (owner, name) in scanned.difference(&tabled) {
        problems.push(format!(
            "msgs/src has {owner}::{name}, missing from rust_constants() in this test (and from the .msg?)"
        ));
    }

    let files = all_files();
    let file_names: BTreeSet<String> = files.iter().map(|f| format!("{}/{}", f.package, f.name)).collect();
    for c in &table {
        if !file_names.contains(&c.owner) {
            problems.push(format!("rust_constants(): {} has no .msg file", c.owner));
        }
    }
    for f in &files {
        let key = format!("{}/{}", f.package, f.name);
        let ours: Vec<&RustConst> = table.iter().filter(|c| c.owner == key).collect();
        let mut seen = BTreeSet::new();
        for mc in f.constants() {
            let at = format!("{}:{}", f.path.display(), mc.line);
            if !seen.insert(mc.name.clone()) {
                problems.push(format!("{at}: constant {} twice", mc.name));
            }
            let Some(rc) = ours.iter().find(|c| c.name == mc.name) else {
                problems.push(format!(
                    "{at}: {} {} = {} has no Rust const {}::{}",
                    mc.typ, mc.name, mc.value, key, mc.name
                ));
                continue;
            };
            match rust_const_type(&mc.typ) {
                Some(t) if t == rc.rust_type || (t == "&str" && rc.rust_type == "&str") => {}
                expected => problems.push(format!(
                    "{at}: {} is {} in the .msg (Rust {}), but {}::{} is {}",
                    mc.name,
                    mc.typ,
                    expected.unwrap_or("?"),
                    rc.rust_owner,
                    rc.name,
                    rc.rust_type
                )),
            }
            match parse_msg_value(&mc.typ, &mc.value) {
                Ok(v) if v == rc.value => {}
                Ok(v) => problems.push(format!("{at}: {} = {v:?} in the .msg, {:?} in Rust", mc.name, rc.value)),
                Err(e) => problems.push(format!("{at}: {}: {e}", mc.name)),
            }
        }
        for rc in &ours {
            if !seen.contains(rc.name) {
                problems.push(format!(
                    "{}::{} = {:?} is not a constant of {}",
                    rc.rust_owner,
                    rc.name,
                    rc.value,
                    f.path.display()
                ));
            }
        }
    }
    report("constants", problems);
}

// ---------------------------------------------------------------------------
// Rust structs ↔ .msg fields

struct RustStruct {
    file: PathBuf,
    fields: Vec<(String, String)>,
}

/// `ros_message!(Type, "pkg", "Name", "../path.msg", [...])` invocations:
/// `pkg/Name` → Rust type ident.
fn ros_message_invocations() -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for path in files_in(&msgs_dir().join("src"), "rs") {
        let text = std::fs::read_to_string(&path).unwrap();
        // rustfmt spreads long invocations over several lines: read each
        // invocation up to its closing `);` as one piece of text.
        for (start, _) in text.match_indices("crate::ros_message!(") {
            let rest = &text[start + "crate::ros_message!(".len()..];
            let body = rest.split(");").next().unwrap_or(rest);
            let args: Vec<&str> = body.split(',').map(|a| a.trim().trim_matches('"')).collect();
            assert!(args.len() >= 4, "{}: cannot read ros_message!({body})", path.display());
            out.insert(format!("{}/{}", args[1], args[2]), args[0].to_owned());
        }
    }
    out
}

/// `pub struct Name { pub field: Type, ... }` in msgs/src, by name.
fn rust_structs() -> BTreeMap<String, RustStruct> {
    let mut out = BTreeMap::new();
    for path in files_in(&msgs_dir().join("src"), "rs") {
        let text = std::fs::read_to_string(&path).unwrap();
        let mut current: Option<(String, Vec<(String, String)>)> = None;
        for line in text.lines() {
            let t = line.trim();
            if current.is_none() {
                if let Some(name) = t.strip_prefix("pub struct ").and_then(|r| r.strip_suffix(" {")) {
                    current = Some((name.to_owned(), Vec::new()));
                }
                continue;
            }
            if t == "}" {
                let (name, fields) = current.take().unwrap();
                out.insert(name, RustStruct { file: path.clone(), fields });
                continue;
            }
            if t.is_empty() || t.starts_with("//") || t.starts_with("#[") {
                continue;
            }
            let decl = t.strip_prefix("pub ").unwrap_or(t);
            let (name, ty) =
                decl.split_once(':').unwrap_or_else(|| panic!("{}: cannot read field {t:?}", path.display()));
            let ty: String = ty.trim().trim_end_matches(',').chars().filter(|c| !c.is_whitespace()).collect();
            current.as_mut().unwrap().1.push((name.trim().to_owned(), ty));
        }
    }
    out
}

#[test]
fn rust_structs_have_the_msg_fields() {
    let invocations = ros_message_invocations();
    let structs = rust_structs();
    let mut problems = Vec::new();
    for f in all_files() {
        let key = format!("{}/{}", f.package, f.name);
        let Some(ident) = invocations.get(&key) else {
            problems.push(format!(
                "{}: no ros_message!(.., \"{}\", \"{}\", ..) in msgs/src",
                f.path.display(),
                f.package,
                f.name
            ));
            continue;
        };
        let Some(s) = structs.get(ident) else {
            problems.push(format!("{key}: struct {ident} not found in msgs/src"));
            continue;
        };
        let want: Vec<(String, Result<String, String>)> =
            f.fields().map(|fl| (fl.name.clone(), fl.typ.rust_type())).collect();
        if want.len() != s.fields.len() || want.iter().zip(&s.fields).any(|((wn, _), (gn, _))| wn != gn) {
            problems.push(format!(
                "{key}: struct {ident} ({}) fields {:?} differ from {} fields {:?}",
                s.file.display(),
                s.fields.iter().map(|(n, _)| n).collect::<Vec<_>>(),
                f.path.display(),
                want.iter().map(|(n, _)| n).collect::<Vec<_>>()
            ));
            continue;
        }
        for (fl, (want_ty, (_, got_ty))) in f.fields().zip(want.iter().map(|(_, t)| t).zip(&s.fields)) {
            match want_ty {
                Ok(w) if w == got_ty => {}
                Ok(w) => problems.push(format!(
                    "{}:{}: {} {} should be {w} in struct {ident}, is {got_ty}",
                    f.path.display(),
                    fl.line,
                    fl.type_text,
                    fl.name
                )),
                Err(e) => problems.push(format!("{}:{}: {}: {e}", f.path.display(), fl.line, fl.name)),
            }
        }
    }
    report("Rust structs vs .msg", problems);
}

#[test]
fn msg_parser_reads_what_it_must() {
    // The parser itself, on the forms the files use (and a few they might).
    assert_eq!(split_comment("uint8 a   # x # y"), ("uint8 a   ", Some("x # y")));
    assert_eq!(split_comment("string S = \"a#b\" # c"), ("string S = \"a#b\" ", Some("c")));
    assert_eq!(MsgType::parse("float64[9]").unwrap().rust_type().unwrap(), "[f64;9]");
    assert_eq!(MsgType::parse("HullPoint[]").unwrap().rust_type().unwrap(), "Vec<HullPoint>");
    assert_eq!(MsgType::parse("std_msgs/Header").unwrap().nested("usv_msgs").unwrap(), "std_msgs/Header");
    assert_eq!(MsgType::parse("KeyValue[]").unwrap().nested("diagnostic_msgs").unwrap(), "diagnostic_msgs/KeyValue");
    assert_eq!(MsgType::parse("byte").unwrap().rust_type().unwrap(), "u8");
    assert!(MsgType::parse("string<=8").unwrap().rust_type().is_err());
    assert!(MsgType::parse("float64[<=3]").unwrap().rust_type().is_err());
    assert!(MsgType::parse("flaot64").is_err());
    assert_eq!(parse_msg_value("int8", "-2"), Ok(Val::Int(-2)));
    assert_eq!(parse_msg_value("byte", "3"), Ok(Val::Int(3)));
    // DiagnosticStatus writes `byte OK=0` (no spaces), NavSatStatus `int8 STATUS_NO_FIX =  -1`.
    let f = parse_msg(&msgs_dir().join("std/diagnostic_msgs/msg/DiagnosticStatus.msg"), "diagnostic_msgs");
    let consts: Vec<(String, String)> = f.constants().map(|c| (c.name.clone(), c.value.clone())).collect();
    assert_eq!(consts[0], ("OK".to_owned(), "0".to_owned()));
    assert_eq!(
        f.fields().map(|f| f.name.as_str()).collect::<Vec<_>>(),
        ["level", "name", "message", "hardware_id", "values"]
    );
    let f = parse_msg(&msgs_dir().join("std/sensor_msgs/msg/NavSatStatus.msg"), "sensor_msgs");
    assert!(f.constants().any(|c| c.name == "STATUS_NO_FIX" && c.value == "-1"));
    // Documentation rule on a synthetic file.
    let lines = vec![
        Line::Comment,
        Line::Field(Field {
            line: 2,
            typ: MsgType::parse("uint8").unwrap(),
            type_text: "uint8".into(),
            name: "a".into(),
            comment: None,
        }),
        Line::Blank,
        Line::Field(Field {
            line: 4,
            typ: MsgType::parse("uint8").unwrap(),
            type_text: "uint8".into(),
            name: "b".into(),
            comment: Some("x".into()),
        }),
        Line::Field(Field {
            line: 5,
            typ: MsgType::parse("uint8").unwrap(),
            type_text: "uint8".into(),
            name: "c".into(),
            comment: None,
        }),
    ];
    assert!(is_documented(&lines, 1));
    assert!(is_documented(&lines, 3));
    assert!(!is_documented(&lines, 4), "another field's trailing comment documents that field only");
}
