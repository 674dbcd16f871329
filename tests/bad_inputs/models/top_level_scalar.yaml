# Bad model, a document that is one scalar, not a mapping.
just some text
