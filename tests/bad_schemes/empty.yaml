# Bad scheme: nothing but comments.
