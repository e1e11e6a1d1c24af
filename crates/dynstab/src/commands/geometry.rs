//! `dynstab geometry`: the summary, three-view and 3-D view of a geometry. Placeholder.
