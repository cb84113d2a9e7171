name: a
name: b
tracker: {}
