"""What the workflow reports: tables across cases, quality gates, figures and renderings."""
