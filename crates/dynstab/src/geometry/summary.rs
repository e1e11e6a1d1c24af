//! The summary of a geometry a user checks a file against. Placeholder.
