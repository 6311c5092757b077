//! A lossless tree of a serialized scene, for overrides and whole-scene checks.
//!
//! `ron::Value` drops struct and enum variant names, so it cannot carry `MmPerHour(50)` back
//! into a typed scene. This tree keeps them: any `Serialize` value becomes a [`Node`], a node can
//! be found and replaced by a dotted path, and the tree renders back to RON text.

use core::fmt;

use serde::ser::{self, Serialize};

/// One serialized value.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Node {
    /// A primitive, already rendered as RON (`1.5`, `"text"`, `true`, `None`, `Linear`).
    Leaf(String),
    /// `[a, b]`.
    Seq(Vec<Node>),
    /// `(a, b)` or `Name(a, b)` (tuple variants and newtype variants carry their name).
    Tuple(Option<&'static str>, Vec<Node>),
    /// `(field: v)` or `Variant(field: v)`.
    Struct(Option<&'static str>, Vec<(&'static str, Node)>),
    /// `{k: v}`.
    Map(Vec<(Node, Node)>),
    /// `Some(v)`.
    Some(Box<Node>),
}

impl Node {
    /// Serializes any value into a tree.
    pub(crate) fn from_value<T: Serialize + ?Sized>(value: &T) -> Result<Node, TreeError> {
        value.serialize(TreeSerializer)
    }

    /// Renders the tree as (compact) RON.
    pub(crate) fn render(&self) -> String {
        let mut out = String::new();
        self.render_into(&mut out);
        out
    }

    fn render_into(&self, out: &mut String) {
        fn list<'a, T: 'a>(
            out: &mut String,
            items: impl IntoIterator<Item = &'a T>,
            mut each: impl FnMut(&mut String, &'a T),
        ) {
            for (i, item) in items.into_iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                each(out, item);
            }
        }
        match self {
            Node::Leaf(text) => out.push_str(text),
            Node::Seq(items) => {
                out.push('[');
                list(out, items, |o, n| n.render_into(o));
                out.push(']');
            }
            Node::Tuple(name, items) => {
                out.push_str(name.unwrap_or(""));
                out.push('(');
                list(out, items, |o, n| n.render_into(o));
                out.push(')');
            }
            Node::Struct(name, fields) => {
                out.push_str(name.unwrap_or(""));
                out.push('(');
                list(out, fields, |o, (k, v)| {
                    o.push_str(k);
                    o.push_str(": ");
                    v.render_into(o);
                });
                out.push(')');
            }
            Node::Map(entries) => {
                out.push('{');
                list(out, entries, |o, (k, v)| {
                    k.render_into(o);
                    o.push_str(": ");
                    v.render_into(o);
                });
                out.push('}');
            }
            Node::Some(inner) => {
                out.push_str("Some(");
                inner.render_into(out);
                out.push(')');
            }
        }
    }

    /// Finds the node at a dotted path (`objects.0.transform.scale`); `Some(..)` is looked
    /// through. The error says which part of the path failed and what was available there.
    pub(crate) fn get_mut(&mut self, path: &str) -> Result<&mut Node, String> {
        let mut node = self;
        let mut walked = String::new();
        for segment in path.split('.') {
            if segment.is_empty() {
                return Err(format!("empty segment in path `{path}`"));
            }
            while let Node::Some(inner) = node {
                node = inner;
            }
            let here = if walked.is_empty() {
                "the scene".to_string()
            } else {
                format!("`{walked}`")
            };
            node = match node {
                Node::Struct(name, fields) => {
                    let available: Vec<&str> = fields.iter().map(|(k, _)| *k).collect();
                    match fields.iter_mut().find(|(k, _)| *k == segment) {
                        Some((_, v)) => v,
                        None => {
                            let kind = name.map(|n| format!(" (a `{n}`)")).unwrap_or_default();
                            return Err(format!(
                                "{here}{kind} has no field `{segment}`; its fields are: {}",
                                available.join(", ")
                            ));
                        }
                    }
                }
                Node::Seq(items) | Node::Tuple(_, items) => {
                    let len = items.len();
                    let index: usize = segment.parse().map_err(|_| {
                        format!("{here} is a list: expected an index 0..{len}, found `{segment}`")
                    })?;
                    items.get_mut(index).ok_or_else(|| {
                        format!("{here} has {len} entries: index {index} is out of range")
                    })?
                }
                Node::Leaf(text) if text == "None" => {
                    return Err(format!(
                        "{here} is None: set it whole instead (`{walked}=(...)`)"
                    ));
                }
                Node::Leaf(text) => {
                    return Err(format!(
                        "{here} is a plain value (`{text}`) and has no field `{segment}`"
                    ));
                }
                // A plugin section's `params`: keys are strings; a key not there yet is added
                // (the registered kind refuses a misspelt one, naming it).
                Node::Map(entries) => {
                    let key = format!("{segment:?}");
                    match entries.iter().position(|(k, _)| k.render() == key) {
                        Some(i) => &mut entries[i].1,
                        None => {
                            entries.push((Node::Leaf(key), Node::Leaf("()".into())));
                            &mut entries.last_mut().expect("just pushed").1
                        }
                    }
                }
                Node::Some(_) => unreachable!("Some is looked through above"),
            };
            if !walked.is_empty() {
                walked.push('.');
            }
            walked.push_str(segment);
        }
        Ok(node)
    }

    /// Visits every leaf with its dotted path (`Some` is looked through, variant names are not
    /// part of paths).
    pub(crate) fn for_each_leaf(&self, path: &mut String, f: &mut impl FnMut(&str, &str)) {
        let len = path.len();
        let mut child = |path: &mut String, seg: &dyn fmt::Display, node: &Node| {
            if !path.is_empty() {
                path.push('.');
            }
            path.push_str(&seg.to_string());
            node.for_each_leaf(path, f);
            path.truncate(len);
        };
        match self {
            Node::Leaf(text) => f(path, text),
            Node::Seq(items) | Node::Tuple(_, items) => {
                for (i, n) in items.iter().enumerate() {
                    child(path, &i, n);
                }
            }
            Node::Struct(_, fields) => {
                for (k, n) in fields {
                    child(path, k, n);
                }
            }
            Node::Map(entries) => {
                for (k, n) in entries {
                    child(path, &k.render(), n);
                }
            }
            Node::Some(inner) => inner.for_each_leaf(path, f),
        }
    }
}

/// An error while building a tree (only from a failing `Serialize` impl).
#[derive(Debug)]
pub(crate) struct TreeError(String);

impl fmt::Display for TreeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl core::error::Error for TreeError {}

impl ser::Error for TreeError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        TreeError(msg.to_string())
    }
}

fn leaf<T: Serialize + ?Sized>(v: &T) -> Result<Node, TreeError> {
    ron::to_string(v)
        .map(Node::Leaf)
        .map_err(|e| TreeError(e.to_string()))
}

struct TreeSerializer;

/// Collects the elements of a sequence, tuple or tuple-like variant.
pub(crate) struct SeqBuilder {
    name: Option<&'static str>,
    tuple: bool,
    items: Vec<Node>,
}

/// Collects the fields of a struct or struct variant.
pub(crate) struct StructBuilder {
    name: Option<&'static str>,
    fields: Vec<(&'static str, Node)>,
}

/// Collects the entries of a map.
pub(crate) struct MapBuilder {
    entries: Vec<(Node, Node)>,
    key: Option<Node>,
}

impl ser::Serializer for TreeSerializer {
    type Ok = Node;
    type Error = TreeError;
    type SerializeSeq = SeqBuilder;
    type SerializeTuple = SeqBuilder;
    type SerializeTupleStruct = SeqBuilder;
    type SerializeTupleVariant = SeqBuilder;
    type SerializeMap = MapBuilder;
    type SerializeStruct = StructBuilder;
    type SerializeStructVariant = StructBuilder;

    fn serialize_bool(self, v: bool) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_i8(self, v: i8) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_i16(self, v: i16) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_i32(self, v: i32) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_i64(self, v: i64) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_u8(self, v: u8) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_u16(self, v: u16) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_u32(self, v: u32) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_u64(self, v: u64) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_f32(self, v: f32) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_f64(self, v: f64) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_char(self, v: char) -> Result<Node, TreeError> {
        leaf(&v)
    }
    fn serialize_str(self, v: &str) -> Result<Node, TreeError> {
        leaf(v)
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<Node, TreeError> {
        Ok(Node::Seq(
            v.iter().map(|b| Node::Leaf(b.to_string())).collect(),
        ))
    }
    fn serialize_none(self) -> Result<Node, TreeError> {
        Ok(Node::Leaf("None".into()))
    }
    fn serialize_some<T: ?Sized + Serialize>(self, value: &T) -> Result<Node, TreeError> {
        Ok(Node::Some(Box::new(value.serialize(TreeSerializer)?)))
    }
    fn serialize_unit(self) -> Result<Node, TreeError> {
        Ok(Node::Leaf("()".into()))
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Node, TreeError> {
        Ok(Node::Leaf("()".into()))
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
    ) -> Result<Node, TreeError> {
        Ok(Node::Leaf(variant.into()))
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<Node, TreeError> {
        Ok(Node::Tuple(None, vec![value.serialize(TreeSerializer)?]))
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<Node, TreeError> {
        Ok(Node::Tuple(
            Some(variant),
            vec![value.serialize(TreeSerializer)?],
        ))
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<SeqBuilder, TreeError> {
        Ok(SeqBuilder {
            name: None,
            tuple: false,
            items: Vec::with_capacity(len.unwrap_or(0)),
        })
    }
    fn serialize_tuple(self, len: usize) -> Result<SeqBuilder, TreeError> {
        Ok(SeqBuilder {
            name: None,
            tuple: true,
            items: Vec::with_capacity(len),
        })
    }
    fn serialize_tuple_struct(self, _: &'static str, len: usize) -> Result<SeqBuilder, TreeError> {
        self.serialize_tuple(len)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<SeqBuilder, TreeError> {
        Ok(SeqBuilder {
            name: Some(variant),
            tuple: true,
            items: Vec::with_capacity(len),
        })
    }
    fn serialize_map(self, _: Option<usize>) -> Result<MapBuilder, TreeError> {
        Ok(MapBuilder {
            entries: Vec::new(),
            key: None,
        })
    }
    fn serialize_struct(self, _: &'static str, len: usize) -> Result<StructBuilder, TreeError> {
        Ok(StructBuilder {
            name: None,
            fields: Vec::with_capacity(len),
        })
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        len: usize,
    ) -> Result<StructBuilder, TreeError> {
        Ok(StructBuilder {
            name: Some(variant),
            fields: Vec::with_capacity(len),
        })
    }
}

impl SeqBuilder {
    fn push<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), TreeError> {
        self.items.push(value.serialize(TreeSerializer)?);
        Ok(())
    }

    fn finish(self) -> Node {
        if self.tuple {
            Node::Tuple(self.name, self.items)
        } else {
            Node::Seq(self.items)
        }
    }
}

impl ser::SerializeSeq for SeqBuilder {
    type Ok = Node;
    type Error = TreeError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), TreeError> {
        self.push(value)
    }
    fn end(self) -> Result<Node, TreeError> {
        Ok(self.finish())
    }
}

impl ser::SerializeTuple for SeqBuilder {
    type Ok = Node;
    type Error = TreeError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), TreeError> {
        self.push(value)
    }
    fn end(self) -> Result<Node, TreeError> {
        Ok(self.finish())
    }
}

impl ser::SerializeTupleStruct for SeqBuilder {
    type Ok = Node;
    type Error = TreeError;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), TreeError> {
        self.push(value)
    }
    fn end(self) -> Result<Node, TreeError> {
        Ok(self.finish())
    }
}

impl ser::SerializeTupleVariant for SeqBuilder {
    type Ok = Node;
    type Error = TreeError;
    fn serialize_field<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), TreeError> {
        self.push(value)
    }
    fn end(self) -> Result<Node, TreeError> {
        Ok(self.finish())
    }
}

impl StructBuilder {
    fn push<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), TreeError> {
        self.fields.push((key, value.serialize(TreeSerializer)?));
        Ok(())
    }
}

impl ser::SerializeStruct for StructBuilder {
    type Ok = Node;
    type Error = TreeError;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), TreeError> {
        self.push(key, value)
    }
    fn end(self) -> Result<Node, TreeError> {
        Ok(Node::Struct(self.name, self.fields))
    }
}

impl ser::SerializeStructVariant for StructBuilder {
    type Ok = Node;
    type Error = TreeError;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), TreeError> {
        self.push(key, value)
    }
    fn end(self) -> Result<Node, TreeError> {
        Ok(Node::Struct(self.name, self.fields))
    }
}

impl ser::SerializeMap for MapBuilder {
    type Ok = Node;
    type Error = TreeError;
    fn serialize_key<T: ?Sized + Serialize>(&mut self, key: &T) -> Result<(), TreeError> {
        self.key = Some(key.serialize(TreeSerializer)?);
        Ok(())
    }
    fn serialize_value<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), TreeError> {
        let key = self
            .key
            .take()
            .ok_or_else(|| TreeError("map value without a key".into()))?;
        self.entries.push((key, value.serialize(TreeSerializer)?));
        Ok(())
    }
    fn end(self) -> Result<Node, TreeError> {
        Ok(Node::Map(self.entries))
    }
}

#[cfg(test)]
mod tests {
    use super::Node;
    use crate::Scene;

    #[test]
    fn render_parses_back_to_the_same_scene() {
        let scene = Scene::default_scene();
        let text = Node::from_value(&scene).unwrap().render();
        let back: Scene = crate::parse::ron_options().from_str(&text).unwrap();
        assert_eq!(back, scene);
    }

    #[test]
    fn leaves_have_dotted_paths() {
        let tree = Node::from_value(&Scene::default_scene()).unwrap();
        let mut leaves = Vec::new();
        tree.for_each_leaf(&mut String::new(), &mut |p, v| {
            leaves.push((p.to_string(), v.to_string()))
        });
        assert!(leaves.contains(&("sph.gravity_m_s2.1".into(), "-9.81".into())));
        assert!(leaves.contains(&("emitters.0.intensity.0".into(), "3000.0".into())));
        assert!(leaves.contains(&("ground.height_m".into(), "0.0".into())));
        assert!(leaves.contains(&("wall.boundary".into(), "WallWeights".into())));
    }

    #[test]
    fn paths_look_through_some_and_variants() {
        let mut tree = Node::from_value(&Scene::default_scene()).unwrap();
        assert_eq!(tree.get_mut("ground.height_m").unwrap().render(), "0.0");
        assert_eq!(
            tree.get_mut("objects.0.shape.floors").unwrap().render(),
            "2"
        );
        assert!(
            tree.get_mut("objects.0.shape.nope")
                .unwrap_err()
                .contains("`Facade`")
        );
    }
}
