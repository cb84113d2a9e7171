name: [unclosed
tracker: {features: }
