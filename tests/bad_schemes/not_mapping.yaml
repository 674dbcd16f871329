# Bad scheme: the top level is a list.
- name: not_mapping
- description: A list instead of a mapping.
