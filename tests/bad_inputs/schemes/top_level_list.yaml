# Bad scheme, a list instead of a mapping.
- name
- orders
