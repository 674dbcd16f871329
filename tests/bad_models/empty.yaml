# Bad model: nothing but a comment.
