// Starts Swagger UI on /docs (service_common.docs). Its settings come from this script tag's
// data attributes, so the page needs no inline script and its CSP can forbid them.
"use strict";
(function () {
  const settings = document.currentScript.dataset;
  window.ui = SwaggerUIBundle({
    url: settings.openapiUrl,
    dom_id: "#swagger-ui",
    layout: "BaseLayout",
    presets: [SwaggerUIBundle.presets.apis, SwaggerUIBundle.SwaggerUIStandalonePreset],
    deepLinking: true,
    displayRequestDuration: true,
    showExtensions: true,
    showCommonExtensions: true,
    // The default validator badge is an image from a public site: no request leaves the host.
    validatorUrl: null,
    // Highlighting a large answer (a 250 kB gesture profile, an MJCF model) freezes the tab for
    // seconds; plain text shows at once.
    syntaxHighlight: { activated: false },
  });
})();
