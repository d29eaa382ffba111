//! The shore control post: the engine for one watched vessel ([`post::Post`]:
//! picture, link, operator actions), its command language ([`script`]) and
//! its words for people ([`view`]). No DDS, no clock reads: the binary feeds
//! it messages and the time.

pub mod link;
pub mod post;
pub mod script;
pub mod tui;
pub mod view;
