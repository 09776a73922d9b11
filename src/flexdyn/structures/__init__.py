"""What flexes: modal models, beams, membranes, whole vehicles."""
