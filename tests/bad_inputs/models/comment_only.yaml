# Bad model, a file with only a comment: no document.
